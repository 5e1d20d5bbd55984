// edgebench prep on the development corpus: accounting, determinism, resume, scale-out,
// hostile inputs, and shards that decode to the meshes stored beside them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "cli_runner.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/core/npy.h"
#include "edgebench/core/quantize.h"
#include "edgebench/load/write.h"
#include "edgebench/prep/config.h"
#include "edgebench/prep/inputs.h"
#include "edgebench/batch/tar_file.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;
using testing::folder_contents;
using testing::read_file;
using testing::run_cli;
using testing::scratch;

const std::string kCorpus = EDGEBENCH_CORPUS;

size_t lines(const std::string& text) { return size_t(std::count(text.begin(), text.end(), '\n')); }

// A prep run of the whole corpus with small shards, so resume has shards to keep.
std::string prep_args(const std::string& input, const std::string& out, const std::string& extra = "") {
  static const std::string config = [] {
    const std::string path = testing::process_scratch("prep_config") + "/small_shards.json";
    std::ofstream(path) << R"({"shard_max_samples": 60, "points": 1024})";
    return path;
  }();
  return "prep --quiet --input " + input + " --out " + out + " --config " + config + " " + extra;
}

// Runs `edgebench ARGS` and kills it (SIGKILL) after `delay_ms`, as a preempted job is.
void run_killed_after(const std::string& args, int delay_ms) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = std::string(EDGEBENCH_CLI) + " " + args;
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), nullptr);
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

class Prep : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::is_directory(kCorpus)) << "development corpus missing: run scripts/fetch-corpus.sh";
  }
};

TEST_F(Prep, EveryInputEndsInTheShardsOrTheFailureLog) {
  const std::string out = scratch("prep_full");
  const auto r = run_cli(prep_args(kCorpus, out, "--threads 2"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  const size_t inputs = list_inputs(kCorpus).size();
  const std::string failures = read_file(out + "/failures.jsonl");
  EXPECT_EQ(index["inputs"], inputs);
  EXPECT_EQ(index["samples"].get<size_t>() + lines(failures), inputs);
  EXPECT_GT(index["samples"].get<size_t>(), 500u);
  std::set<std::string> stages;
  std::istringstream in(failures);
  for (std::string line; std::getline(in, line);) {
    const auto f = nlohmann::json::parse(line);
    EXPECT_FALSE(f["reason"].get<std::string>().empty()) << line;
    EXPECT_FALSE(f["path"].get<std::string>().empty()) << line;
    stages.insert(f["stage"]);
  }
  EXPECT_TRUE(stages.count("dedupe")) << "the corpus holds duplicates";
  EXPECT_TRUE(stages.count("filter")) << "the corpus holds meshes above 4000 faces";
}

TEST_F(Prep, EveryTokenSequenceDecodesToTheMeshBesideIt) {
  const std::string out = scratch("prep_decode");
  ASSERT_EQ(run_cli(prep_args(kCorpus, out)).code, 0);
  size_t checked = 0;
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  for (const auto& shard : index["shards"]) {
    std::map<std::string, std::map<std::string, std::string>> samples;  // key -> field -> bytes
    for (auto& m : read_shard(out + "/" + shard["name"].get<std::string>())) {
      const size_t dot = m.name.find('.');
      ASSERT_NE(dot, std::string::npos) << m.name;
      EXPECT_EQ(m.name.find('/'), std::string::npos) << m.name;
      samples[m.name.substr(0, dot)][m.name.substr(dot + 1)] = std::move(m.data);
    }
    for (const auto& [key, fields] : samples) {
      ASSERT_EQ(fields.size(), 4u) << key;
      const auto meta = nlohmann::json::parse(fields.at("json"));
      const auto ids = parse_npy_integers(fields.at("tokens.npy"), key);
      const Tokens tokens(ids.begin(), ids.end());
      const DecodeResult d = decode_edgerunner(tokens);
      ASSERT_TRUE(d.ok()) << key << ": " << d.error->reason;
      const QuantizedMesh stored = parse_quantized_ply(fields.at("mesh.ply"), 512);
      EXPECT_TRUE(same_triangles(d.mesh, stored, true)) << key;
      EXPECT_EQ(meta["faces"], stored.face_count()) << key;
      EXPECT_EQ(meta["tokens"], tokens.size()) << key;
      EXPECT_EQ(fields.at("points.npy").size() % 64, 0u);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500u);
}

// Also the same bytes whether inputs are processed in helper processes (the default) or in
// this one: the helper runs the same process_input and sends its result back.
TEST_F(Prep, SameBytesWithOneOrTwoThreadsInOrOutOfHelpers) {
  const std::string one = scratch("prep_t1"), two = scratch("prep_t2"), local = scratch("prep_local");
  ASSERT_EQ(run_cli(prep_args(kCorpus, one, "--threads 1 --augment 1")).code, 0);
  ASSERT_EQ(run_cli(prep_args(kCorpus, two, "--threads 2 --augment 1")).code, 0);
  ASSERT_EQ(run_cli(prep_args(kCorpus, local, "--threads 2 --augment 1 --no-isolation")).code, 0);
  const auto a = folder_contents(one);
  EXPECT_GT(a.size(), 8u);
  for (const auto& other : {folder_contents(two), folder_contents(local)}) {
    ASSERT_EQ(a.size(), other.size());
    for (const auto& [name, bytes] : a) EXPECT_TRUE(other.count(name) && other.at(name) == bytes) << name;
  }
}

// kill -9 at random points of a run (a fixed seed: the same points on every run of the test),
// then --resume: the result equals an uninterrupted run, no sample lost or written twice.
TEST_F(Prep, KilledAndResumedRunsGiveTheSameBytes) {
  const std::string reference = scratch("prep_ref");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run_cli(prep_args(kCorpus, reference, "--threads 2")).code, 0);
  const int run_ms = int(std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count());
  const auto want = folder_contents(reference);
  std::mt19937 rng(20261213);
  std::vector<int> delays;
  for (int i = 0; i < 6; ++i) delays.push_back(50 + int(rng() % uint32_t(std::max(100, run_ms))));  // within the run's length
  for (int delay_ms : delays) {
    const std::string out = scratch("prep_killed");
    run_killed_after(prep_args(kCorpus, out, "--threads 2"), delay_ms);
    for (const auto& e : fs::directory_iterator(out))
      if (e.path().extension() == ".tar") {
        EXPECT_NO_THROW(read_shard(e.path().string())) << "a final name holds a whole shard";
      }
    const auto r = run_cli(prep_args(kCorpus, out, "--threads 2 --resume"));
    ASSERT_EQ(r.code, 0) << r.output;
    const auto got = folder_contents(out);
    EXPECT_EQ(got.size(), want.size()) << "killed after " << delay_ms << " ms";
    for (const auto& [name, bytes] : want) EXPECT_TRUE(got.count(name) && got.at(name) == bytes) << name << " after " << delay_ms << " ms";
  }
}

// A run killed half-way and resumed with another spelling of the same --input ("DIR/./"): the
// samples record the paths the folder's own spelling gives, so the folder equals an
// uninterrupted run's byte for byte (the new spelling was recorded in 266 of 858 members).
TEST_F(Prep, ResumeWithAnotherSpellingOfTheInputGivesTheSameBytes) {
  const std::string reference = scratch("prep_spelling_ref");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run_cli(prep_args(kCorpus, reference, "--threads 2")).code, 0);
  const int run_ms = int(std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count());
  const std::string out = scratch("prep_spelling");
  run_killed_after(prep_args(kCorpus, out, "--threads 2"), std::max(50, run_ms / 2));
  const auto r = run_cli(prep_args(std::string(kCorpus) + "/./", out, "--threads 2 --resume"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto want = folder_contents(reference), got = folder_contents(out);
  EXPECT_EQ(got.size(), want.size());
  for (const auto& [name, bytes] : want) EXPECT_TRUE(got.count(name) && got.at(name) == bytes) << name;
  EXPECT_EQ(read_file(out + "/samples.jsonl").find("/./"), std::string::npos);
}

TEST_F(Prep, ResumeRefusesAnotherConfigAndAFreshRunRefusesAnOldFolder) {
  const std::string out = scratch("prep_refuse");
  ASSERT_EQ(run_cli(prep_args(kCorpus, out)).code, 0);
  auto r = run_cli(prep_args(kCorpus, out));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("earlier prep run"), std::string::npos) << r.output;
  r = run_cli(prep_args(kCorpus, out, "--resume --seed 5"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("cannot resume"), std::string::npos) << r.output;
  r = run_cli(prep_args(kCorpus, out, "--resume"));
  EXPECT_EQ(r.code, 0) << "resuming a finished run is a no-op: " << r.output;
}

TEST_F(Prep, FourPartsMergedHoldTheSamplesOfOneFullRun) {
  const std::string full = scratch("prep_whole");
  ASSERT_EQ(run_cli(prep_args(kCorpus, full)).code, 0);
  std::string parts;
  for (int i = 0; i < 4; ++i) {
    const std::string part = scratch("prep_part" + std::to_string(i));
    const auto r = run_cli(prep_args(kCorpus, part, "--shard-index " + std::to_string(i) + " --num-shards 4"));
    ASSERT_EQ(r.code, 0) << r.output;
    parts += " " + part;
  }
  const std::string merged = scratch("prep_merged");
  fs::remove_all(merged);
  const auto r = run_cli("merge" + parts + " --out " + merged);
  ASSERT_EQ(r.code, 0) << r.output;
  auto members = [](const std::string& dir) {
    std::map<std::string, std::string> all;
    const auto index = nlohmann::json::parse(read_file(dir + "/index.json"));
    for (const auto& s : index["shards"])
      for (auto& m : read_shard(dir + "/" + s["name"].get<std::string>())) all[m.name] = std::move(m.data);
    return all;
  };
  const auto a = members(full), b = members(merged);
  EXPECT_GT(a.size(), 2000u);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b) << "the same members with the same bytes";
  EXPECT_EQ(read_file(full + "/failures.jsonl"), read_file(merged + "/failures.jsonl"));
}

TEST_F(Prep, FullDiskOrUnwritableOutputGivesAClearErrorAndNoHalfShard) {
  const std::string out = scratch("prep_full_disk");
  // Files may not grow past 4 MB (sh counts 512-byte blocks), as on a full disk.
  const auto [code, output] = run_cli("prep --quiet --input " + kCorpus + " --out " + out, "ulimit -f 8192; exec ");
  EXPECT_EQ(code, 1) << output;
  EXPECT_NE(output.find("cannot write"), std::string::npos) << output;
  EXPECT_NE(output.find("File too large"), std::string::npos) << output;
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "temporary shard left behind";
    if (e.path().extension() == ".tar") {
      EXPECT_NO_THROW(read_shard(e.path().string()));
    }
  }
  std::ofstream(scratch("prep_blocked") + "/file") << "x";
  const auto blocked = run_cli("prep --quiet --input " + kCorpus + " --out " + std::string(EDGEBENCH_TEST_TMP) + "/prep_blocked/file/out");
  EXPECT_EQ(blocked.code, 1);
  EXPECT_NE(blocked.output.find("cannot create the output folder"), std::string::npos) << blocked.output;
}

// A TOML config sets the same keys as a JSON one, and is checked as strictly; a prep run
// takes it (the effective config in index.json).
TEST(PrepConfigFile, TomlAndJsonGiveTheSameConfig) {
  const std::string dir = scratch("prep_config_files");
  std::ofstream(dir + "/c.toml") << "# knobs\npoints = 256\naugment = 2\nbound = 0.9\ntokenizer = \"amt\"\ndedupe = false\n"
                                    "shard_max_bytes = 1_000_000\n";
  std::ofstream(dir + "/c.json") << R"({"points": 256, "augment": 2, "bound": 0.9, "tokenizer": "amt", "dedupe": false,
                                       "shard_max_bytes": 1000000})";
  const PrepConfig toml = load_prep_config(dir + "/c.toml"), json = load_prep_config(dir + "/c.json");
  EXPECT_EQ(prep_config_json(toml), prep_config_json(json));
  EXPECT_EQ(toml.points, 256u);
  EXPECT_EQ(toml.tokenizer, "amt");
  EXPECT_FALSE(toml.dedupe);
  EXPECT_NE(prep_config_json(toml), prep_config_json(PrepConfig{}));

  const std::vector<std::pair<std::string, std::string>> bad = {
      {"points = \n", "c_bad.toml:1:"},                  // syntax: line and column
      {"[section]\npoints = 3\n", "unknown config key 'section'"},
      {"colour = 3\n", "unknown config key 'colour'"},
      {"points = \"many\"\n", "config key 'points'"},
      {"points = -5\n", "config key 'points'"}};
  for (const auto& [text, expected] : bad) {
    std::ofstream(dir + "/c_bad.toml") << text;
    try {
      load_prep_config(dir + "/c_bad.toml");
      ADD_FAILURE() << text << " was accepted";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << text << " -> " << e.what();
      EXPECT_NE(std::string(e.what()).find("c_bad.toml"), std::string::npos) << e.what();
    }
  }

  std::ofstream(dir + "/t.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto r = run_cli("prep --quiet --input " + dir + "/t.obj --out " + dir + "/out --config " + dir + "/c.toml");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto index = nlohmann::json::parse(read_file(dir + "/out/index.json"));
  EXPECT_EQ(index["config"]["points"], 256);
  EXPECT_EQ(index["config"]["tokenizer"], "amt");
  EXPECT_EQ(index["samples"], 3);  // the original and augment = 2 variants
}

TEST(PrepParts, SplitsAreContiguousAndCoverEverything) {
  size_t covered = 0;
  for (size_t i = 0; i < 7; ++i) {
    const auto [b, e] = part_range(100, Part{i, 7});
    EXPECT_EQ(b, covered);
    covered = e;
  }
  EXPECT_EQ(covered, 100u);
  // A re-submitted Slurm task (sbatch --array=2) sees TASK_ID 2, TASK_MIN 2, TASK_COUNT 1: the
  // array size is never taken from the environment, so it stays part 2 of the given count.
  setenv("SLURM_ARRAY_TASK_ID", "2", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "2", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "1", 1);
  EXPECT_THROW(resolve_part(std::nullopt, std::nullopt), MeshError) << "no count given: an error, not part 0 of 1";
  Part p = resolve_part(std::nullopt, 16);
  EXPECT_EQ(p.index, 2u);
  EXPECT_EQ(p.count, 16u);
  setenv("EDGEBENCH_NUM_PARTS", "8", 1);
  p = resolve_part(std::nullopt, std::nullopt);
  EXPECT_EQ(p.index, 2u);
  EXPECT_EQ(p.count, 8u);
  p = resolve_part(1, 2);  // flags win
  EXPECT_EQ(p.index, 1u);
  EXPECT_EQ(p.count, 2u);
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_MIN");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("EDGEBENCH_NUM_PARTS");
  EXPECT_THROW(resolve_part(1, std::nullopt), MeshError) << "--shard-index without --num-shards";
  EXPECT_THROW(resolve_part(std::nullopt, 4), MeshError) << "--num-shards without an index";
  setenv("JOB_COMPLETION_INDEX", "2", 1);
  EXPECT_THROW(resolve_part(std::nullopt, std::nullopt), MeshError) << "a count is needed";
  setenv("EDGEBENCH_NUM_PARTS", "4", 1);
  EXPECT_EQ(resolve_part(std::nullopt, std::nullopt).index, 2u);
  unsetenv("JOB_COMPLETION_INDEX");
  unsetenv("EDGEBENCH_NUM_PARTS");
  EXPECT_THROW(resolve_part(4, 4), MeshError);
}

TEST(PrepKeys, AreTarSafeForHostileUids) {
  for (const std::string& uid : {std::string("a/b/../c.d"), std::string("x\0y", 3), std::string(300, '.'), std::string("")}) {
    const std::string key = sample_key(7, uid, 2);
    EXPECT_EQ(key.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-"), std::string::npos) << key;
    EXPECT_LE(key.size() + std::string(".tokens.npy").size(), 100u);
  }
}

// Every sample's KEY.json, by uid (the file name in these flat folders).
std::map<std::string, nlohmann::json> sample_metadata(const std::string& out) {
  std::map<std::string, nlohmann::json> by_uid;
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  for (const auto& shard : index["shards"])
    for (auto& m : read_shard(out + "/" + shard["name"].get<std::string>()))
      if (m.name.size() > 5 && m.name.compare(m.name.size() - 5, 5, ".json") == 0) {
        const auto j = nlohmann::json::parse(m.data);
        by_uid[j["uid"].get<std::string>()] = j;
      }
  return by_uid;
}

// The orient stage (issue 16): an inside-out input comes out outward by default, as it was with
// "keep"; a self-intersecting one is refused by max_self_intersections with the count.
TEST(PrepOrient, InsideOutInputsComeOutOutwardAndSelfIntersectingOnesCanBeRefused) {
  const std::string in = scratch("orient_in");
  const Mesh sphere = dequantize_mesh(testing::lattice_sphere(8, 12));
  Mesh inside_out = sphere, overlapping = sphere;
  for (size_t f = 0; f < inside_out.face_count(); ++f) std::swap(inside_out.faces[3 * f + 1], inside_out.faces[3 * f + 2]);
  for (size_t i = 0; i < sphere.positions.size(); ++i) overlapping.positions.push_back(sphere.positions[i] + (i % 3 == 0 ? 0.5f : 0));
  for (uint32_t v : sphere.faces) overlapping.faces.push_back(v + uint32_t(sphere.vertex_count()));
  write_obj(in + "/sphere.obj", dequantize_mesh(testing::lattice_sphere(6, 10)));  // another mesh: dedupe keeps it
  write_obj(in + "/inside_out.obj", inside_out);
  write_obj(in + "/overlapping.obj", overlapping);
  const std::string configs = scratch("orient_configs");
  std::ofstream(configs + "/filter.json") << R"({"max_self_intersections": 0, "points": 64})";
  std::ofstream(configs + "/keep.json") << R"({"orient": "keep", "points": 64})";
  const std::string out = scratch("orient_out"), kept = scratch("orient_kept");
  ASSERT_EQ(run_cli("prep --quiet --input " + in + " --out " + out + " --config " + configs + "/filter.json").code, 0);
  ASSERT_EQ(run_cli("prep --quiet --input " + in + " --out " + kept + " --config " + configs + "/keep.json").code, 0);
  auto samples = sample_metadata(out), keep = sample_metadata(kept);
  ASSERT_EQ(samples.size(), 2u) << read_file(out + "/failures.jsonl");
  const auto& repaired = samples["inside_out.obj"]["surface"];
  EXPECT_EQ(repaired["orient"], "outward");
  EXPECT_EQ(repaired["flipped_faces"], inside_out.face_count());
  EXPECT_LT(repaired["signed_volume_before"].get<double>(), 0);
  EXPECT_GT(repaired["signed_volume"].get<double>(), 0);
  EXPECT_EQ(repaired["closed_components"], 1);
  EXPECT_EQ(repaired["outward_closed_components"], 1);
  EXPECT_EQ(repaired["self_intersections"], 0);
  EXPECT_EQ(samples["sphere.obj"]["surface"]["flipped_faces"], 0);
  EXPECT_EQ(keep["inside_out.obj"]["surface"]["flipped_faces"], 0);
  EXPECT_LT(keep["inside_out.obj"]["surface"]["signed_volume"].get<double>(), 0);
  EXPECT_TRUE(keep["inside_out.obj"]["surface"]["self_intersections"].is_null()) << "not counted by default";
  const std::string failures = read_file(out + "/failures.jsonl");
  EXPECT_NE(failures.find("overlapping.obj"), std::string::npos);
  EXPECT_NE(failures.find("self-intersecting face pairs > max_self_intersections 0"), std::string::npos) << failures;
  // The front-facing share of the outside-visible area, before and after (issue 34).
  EXPECT_LT(repaired["front_facing_share_before"].get<double>(), 0.01);
  EXPECT_GT(repaired["front_facing_share"].get<double>(), 0.99);
  EXPECT_EQ(keep["inside_out.obj"]["surface"]["front_facing_share"], keep["inside_out.obj"]["surface"]["front_facing_share_before"]);
}

// An open mesh with no closed part, inside-out (a building of a mirrored export): outward turns
// it to the side the outside sees, and KEY.json says so (issue 34).
TEST(PrepOrient, AnInsideOutOpenMeshComesOutFacingTheOutside) {
  const std::string in = scratch("orient_open_in");
  Mesh box = testing::unit_cube();  // wound inward; without its y = 1 top it is an open box
  std::vector<uint32_t> faces;
  for (size_t f = 0; f < box.face_count(); ++f) {
    const uint32_t* t = &box.faces[3 * f];
    if (box.positions[3 * t[0] + 1] == 1 && box.positions[3 * t[1] + 1] == 1 && box.positions[3 * t[2] + 1] == 1) continue;
    faces.insert(faces.end(), t, t + 3);
  }
  box.faces = faces;
  write_obj(in + "/open_box.obj", box);
  const std::string out = scratch("orient_open_out");
  ASSERT_EQ(run_cli("prep --quiet --points 64 --input " + in + " --out " + out).code, 0);
  auto samples = sample_metadata(out);
  const auto& s = samples["open_box.obj"]["surface"];
  EXPECT_EQ(s["closed_components"], 0);
  EXPECT_EQ(s["flipped_faces"], box.face_count());
  EXPECT_EQ(s["patches_flipped_by_view"], 1);
  EXPECT_LT(s["front_facing_share_before"].get<double>(), 0.4);
  EXPECT_GT(s["front_facing_share"].get<double>(), 0.6);
}

TEST(PrepHostile, BadFilesAreLoggedAndTheRunGoesOn) {
  const std::string in = scratch("hostile_in");
  write_obj(in + "/good.obj", [] {
    Mesh m;
    m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1};
    m.faces = {0, 1, 2, 0, 2, 3};
    return m;
  }());
  std::ofstream(in + "/garbage.obj", std::ios::binary) << std::string("\x7f\x45\x4c\x46\x02\x01 not a mesh \xff", 20);
  std::ofstream(in + "/nan.obj") << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(in + "/inf.obj") << "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(in + "/range.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\nf -9 1 2\n";
  std::ofstream(in + "/truncated.ply", std::ios::binary) << "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                                              "property float x\nproperty float y\nproperty float z\n"
                                                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n\x01\x02";
  std::ofstream(in + "/huge_header.ply", std::ios::binary) << "ply\nformat binary_little_endian 1.0\nelement vertex 2147483647\n"
                                                                "property float x\nproperty float y\nproperty float z\n"
                                                                "element face 2147483647\nproperty list uchar int vertex_indices\nend_header\n";
  {  // a 10-million-face file (sparse), refused by size before it is read
    std::ofstream(in + "/ten_million.ply", std::ios::binary) << "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                                                  "property float x\nproperty float y\nproperty float z\n"
                                                                  "element face 10000000\nproperty list uchar int vertex_indices\nend_header\n";
    fs::resize_file(in + "/ten_million.ply", 130'000'100);
  }
  std::ofstream(in + "/zero_area.obj") << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
  std::ofstream(in + "/truncated.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2";  // cut inside the only face
  {  // a GLB cut inside its JSON chunk: the header promises 1,000 bytes, 46 are there
    std::string glb("glTF\x02\0\0\0\xe8\x03\0\0\x64\0\0\0JSON{\"asset\":{\"version\":\"2.0\"},\"meshes\":[", 46);
    std::ofstream(in + "/truncated.glb", std::ios::binary) << glb;
  }
  std::ofstream(in + "/escape.gltf") << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
      "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":36,"uri":"../../../../etc/passwd"}],
      "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}]})";
  const std::string config = std::string(EDGEBENCH_TEST_TMP) + "/hostile.json";
  std::ofstream(config) << R"({"max_file_bytes": 67108864, "points": 64})";
  const std::string out = scratch("hostile_out");
  const auto r = run_cli("prep --quiet --input " + in + " --out " + out + " --config " + config);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  const std::string failures = read_file(out + "/failures.jsonl");
  EXPECT_EQ(index["samples"], 1) << failures;
  EXPECT_EQ(index["samples"].get<size_t>() + lines(failures), 12u) << failures;
  EXPECT_NE(failures.find("truncated.obj"), std::string::npos) << failures;
  EXPECT_NE(failures.find("truncated.glb"), std::string::npos) << failures;
  EXPECT_NE(failures.find("file too large"), std::string::npos) << failures;
  EXPECT_NE(failures.find("outside its folder"), std::string::npos) << failures;
  EXPECT_NE(failures.find("NaN or infinite"), std::string::npos) << failures;
  EXPECT_NE(failures.find("header declares 2147483647 elements"), std::string::npos) << failures;
}

// A crash or a hang inside the importer costs one input: loading runs in helper processes.
// The helper's test hook (EDGEBENCH_LOAD_WORKER_FAULT) raises a real SIGSEGV or sleeps.
TEST(PrepIsolation, ImporterCrashOrHangCostsOneInput) {
  const std::string in = scratch("isolation_in");
  for (const char* name : {"a_good.obj", "b_crash_me.obj", "c_hang_me.obj", "d_good.obj"})
    std::ofstream(in + "/" + name) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv " << (name[0] - 'a' + 1) << " 1 1\nf 1 2 3\nf 1 3 4\n";
  for (const std::string fault : {"crash:crash_me", "hang:hang_me"}) {
    const std::string out = scratch("isolation_out");
    ::setenv("EDGEBENCH_LOAD_WORKER_FAULT", fault.c_str(), 1);
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_cli("prep --quiet --points 16 --load-timeout 2 --input " + in + " --out " + out);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ::unsetenv("EDGEBENCH_LOAD_WORKER_FAULT");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
    const std::string failures = read_file(out + "/failures.jsonl");
    EXPECT_EQ(index["samples"], 3) << failures;
    ASSERT_EQ(lines(failures), 1u) << failures;
    if (fault[0] == 'c') {
      EXPECT_NE(failures.find("b_crash_me.obj"), std::string::npos) << failures;
      EXPECT_NE(failures.find("the loader helper crashed (signal "), std::string::npos) << failures;  // 11, or 6 under ASan
    } else {
      EXPECT_NE(failures.find("c_hang_me.obj"), std::string::npos) << failures;
      EXPECT_NE(failures.find("exceeded the time budget of 2"), std::string::npos) << failures;
      EXPECT_LT(seconds, 30.0);  // the hung helper was stopped, not waited for (it sleeps an hour)
    }
  }
}

// The helper returns the same mesh, attributes and errors as loading in process.
TEST(PrepIsolation, HelperLoadsTheSameMeshAsInProcess) {
  const std::string in = scratch("isolation_same");
  std::ofstream(in + "/m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl red\nf 1/1 2/2 3/3\n";
  std::ofstream(in + "/m.mtl") << "newmtl red\nKd 1 0 0\n";
  IsolationOptions isolation;
  isolation.worker_command = {(fs::path(EDGEBENCH_CLI).parent_path() / "edgebench-load-worker").string()};
  const MeshLoader helper(isolation), local;
  ASSERT_TRUE(helper.isolated());
  const Mesh a = helper.load(in + "/m.obj"), b = local.load(in + "/m.obj");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.uvs, b.uvs);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) EXPECT_EQ(a.materials[i].base_color[0], b.materials[i].base_color[0]);
  std::string ea, eb;
  try { helper.load(in + "/missing.obj"); } catch (const MeshError& e) { ea = e.what(); }
  try { local.load(in + "/missing.obj"); } catch (const MeshError& e) { eb = e.what(); }
  EXPECT_FALSE(ea.empty());
  EXPECT_EQ(ea, eb);
}

// A helper that cannot work (missing binary, exits at once) stops the run with a clear error
// instead of failing every input alike.
TEST(PrepIsolation, BrokenHelperIsAnErrorOfTheRunNotOfTheInputs) {
  const std::string in = scratch("isolation_broken");
  std::ofstream(in + "/t.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (const std::string helper : {"/bin/false", "/nonexistent/edgebench-load-worker"}) {
    IsolationOptions isolation;
    isolation.worker_command = {helper};
    const MeshLoader loader(isolation);
    try {
      loader.load(in + "/t.obj");
      ADD_FAILURE() << helper << " loaded a mesh";
    } catch (const MeshError& e) {
      ADD_FAILURE() << helper << " was blamed on the input: " << e.what();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("helper"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace edgebench
