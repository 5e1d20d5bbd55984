// prep, merge and render at the edges where people run them at scale (issue 14): folders that
// already hold files, failed and concurrent writers, re-submitted parts, odd file names, hostile
// glTF, and the exit codes. Each reproduction of the issue is one test here.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "cli_runner.h"
#include "edgebench/batch/inputs.h"
#include "edgebench/load/load.h"
#include "edgebench/core/npy.h"
#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/prep/pipeline.h"
#include "edgebench/batch/tar_file.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;
using testing::folder_contents;
using testing::read_file;
using testing::run_cli;
using testing::scratch;

// EDGEBENCH_SAFETY_CORPUS runs every test on another corpus (docs/CORPUS2.md: the second one).
const std::string kCorpus = std::getenv("EDGEBENCH_SAFETY_CORPUS") ? std::getenv("EDGEBENCH_SAFETY_CORPUS") : EDGEBENCH_CORPUS;
const std::string kTmp = EDGEBENCH_TEST_TMP;

size_t lines(const std::string& text) { return size_t(std::count(text.begin(), text.end(), '\n')); }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The CLI run with `args` ends with `code` and says `text`.
void expect_refusal(const std::string& args, int code, const std::string& text) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.code, code) << args << ": " << r.output;
  EXPECT_TRUE(has(r.output, text)) << args << ": " << r.output;
}

// A manifest of `n` corpus meshes (the same ones on every run), small shards, few points.
struct Input {
  std::string manifest, config;
};

const Input& small_input(size_t n = 60) {
  static const Input input = [n] {
    const std::string dir = testing::process_scratch("safety_input");
    std::string text;
    const auto items = list_inputs(kCorpus);
    for (size_t i = 0; i < items.size() && i < n; ++i) text += items[i].path + "\t" + items[i].uid + "\n";
    Input in{dir + "/inputs.txt", dir + "/config.json"};
    std::ofstream(in.manifest) << text;
    std::ofstream(in.config) << R"({"shard_max_samples": 7, "points": 256})";
    return in;
  }();
  return input;
}

std::string prep(const std::string& out, const std::string& extra = "", const std::string& config = small_input().config) {
  return "prep --quiet --threads 2 --input " + small_input().manifest + " --out " + out + " --config " + config + " " + extra;
}

// What a training set is: every member of the shards index.json lists, and the failure log.
struct TrainingSet {
  std::map<std::string, std::string> members;
  std::string failures;
  bool operator==(const TrainingSet& o) const { return members == o.members && failures == o.failures; }
};

TrainingSet training_set(const std::string& out) {
  TrainingSet t;
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  for (const auto& s : index["shards"])
    for (auto& m : read_shard(out + "/" + s["name"].get<std::string>())) t.members[m.name] = std::move(m.data);
  t.failures = read_file(out + "/failures.jsonl");
  return t;
}

const TrainingSet& reference_set() {
  static const TrainingSet ref = [] {
    const std::string out = testing::process_scratch("safety_reference");
    const auto r = run_cli(prep(out));
    EXPECT_EQ(r.code, 0) << r.output;
    return training_set(out);
  }();
  return ref;
}

// A folder's files, without the lock file (a refused or killed writer may leave or rewrite it).
std::map<std::string, std::string> snapshot(const std::string& dir) {
  if (!fs::exists(dir)) return {{"(absent)", ""}};
  auto files = folder_contents(dir);
  files.erase(OutputLock::kFileName);
  return files;
}

std::vector<std::string> verify(const std::string& out) { return verify_prep_output(out); }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

pid_t spawn_cli(const std::string& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec " + std::string(EDGEBENCH_CLI) + " " + args + " >" + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
    _exit(127);
  }
  return pid;
}

int wait_cli(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

TEST(PrepSafety, AFreshRunRefusesAFolderWithOtherFilesAndDeletesNothing) {
  const std::string f = scratch("safety_foreign");
  std::ofstream(f + "/shard-000007.tar") << "x\n";
  std::ofstream(f + "/a.tmp") << "x\n";
  const auto before = folder_contents(f);
  auto r = run_cli(prep(f));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "not empty and not a prep run")) << r.output;
  EXPECT_TRUE(has(r.output, "shard-000007.tar")) << "the message lists what is there: " << r.output;
  EXPECT_EQ(folder_contents(f), before) << "nothing removed or added";
  r = run_cli(prep(f, "--force"));  // removes prep-named files only, after naming each
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "removing " + f + "/shard-000007.tar")) << r.output;
  EXPECT_EQ(read_file(f + "/a.tmp"), "x\n") << "a file prep does not name is kept";
  EXPECT_TRUE(verify(f).empty()) << joined(verify(f));
  EXPECT_TRUE(training_set(f) == reference_set());
}

TEST(PrepSafety, AFailedMergeLeavesNothingAndALaterMergeHoldsOnlyItsOwnShards) {
  std::vector<std::string> p3, p2;
  for (int i = 0; i < 3; ++i) {
    p3.push_back(scratch("safety_p3_" + std::to_string(i)));
    ASSERT_EQ(run_cli(prep(p3.back(), "--shard-index " + std::to_string(i) + " --num-shards 3")).code, 0);
  }
  for (int i = 0; i < 2; ++i) {
    p2.push_back(scratch("safety_p2_" + std::to_string(i)));
    ASSERT_EQ(run_cli(prep(p2.back(), "--shard-index " + std::to_string(i) + " --num-shards 2")).code, 0);
  }
  const std::string m = kTmp + "/safety_merged";
  fs::remove_all(m);
  auto r = run_cli("merge " + p3[0] + " " + p3[1] + " " + p3[2] + " /nonexistent --out " + m);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_FALSE(fs::exists(m)) << "a failed merge leaves --out as it was (absent)";
  for (const auto& e : fs::directory_iterator(kTmp))
    EXPECT_FALSE(has(e.path().filename().string(), "safety_merged.merge-")) << "staging folder left: " << e.path();
  r = run_cli("merge " + p2[0] + " " + p2[1] + " --out " + m);
  ASSERT_EQ(r.code, 0) << r.output;
  size_t tar_files = 0;
  for (const auto& e : fs::directory_iterator(m)) tar_files += e.path().extension() == ".tar";
  const auto index = nlohmann::json::parse(read_file(m + "/index.json"));
  EXPECT_EQ(index["shards"].size(), tar_files) << "every shard file is listed, no leftovers";
  EXPECT_TRUE(verify(m).empty()) << joined(verify(m));
  EXPECT_TRUE(training_set(m) == reference_set()) << "two parts merged hold one full run's samples";
  r = run_cli("merge " + p3[0] + " " + p3[1] + " " + p3[2] + " --out " + m);
  EXPECT_EQ(r.code, 1) << "a merge never writes over an output: " << r.output;
}

TEST(PrepSafety, AMergeRefusesAPartWithATruncatedShardAndWritesNothing) {
  std::vector<std::string> parts;
  for (int i = 0; i < 2; ++i) {
    parts.push_back(scratch("safety_trunc_" + std::to_string(i)));
    ASSERT_EQ(run_cli(prep(parts.back(), "--shard-index " + std::to_string(i) + " --num-shards 2")).code, 0);
  }
  const std::string shard = parts[1] + "/shard-000001.tar";
  const std::string head = read_file(shard).substr(0, 2000);  // head -c 2000
  std::ofstream(shard, std::ios::binary | std::ios::trunc) << head;
  const auto problems = verify(parts[1]);
  ASSERT_FALSE(problems.empty());
  EXPECT_TRUE(has(problems.front(), "shard-000001.tar")) << joined(problems);
  const std::string m = kTmp + "/safety_trunc_merged";
  fs::remove_all(m);
  const auto r = run_cli("merge " + parts[0] + " " + parts[1] + " --out " + m);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "shard-000001.tar")) << r.output;
  EXPECT_FALSE(fs::exists(m));
}

TEST(PrepSafety, MergeRefusesPartsOfAnotherConfigNamingTheField) {
  const std::string a = scratch("safety_cfg_a"), b = scratch("safety_cfg_b");
  ASSERT_EQ(run_cli(prep(a, "--shard-index 0 --num-shards 2")).code, 0);
  ASSERT_EQ(run_cli(prep(b, "--shard-index 1 --num-shards 2 --seed 9")).code, 0);
  const std::string m = kTmp + "/safety_cfg_m";
  fs::remove_all(m);
  const auto r = run_cli("merge " + a + " " + b + " --out " + m);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.output, "config.seed")) << r.output;
  EXPECT_FALSE(fs::exists(m));
}

TEST(PrepSafety, AReSubmittedPartProcessesOnlyThatPart) {
  const std::string out = scratch("safety_resubmit");
  // What sbatch --array=2 sets for a re-submitted task: the array is [2, 2].
  const std::string env = "SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=2 SLURM_ARRAY_TASK_MAX=2 SLURM_ARRAY_TASK_COUNT=1 ";
  auto r = run_cli(prep(out), env);
  EXPECT_EQ(r.code, 2) << "no part count given (a usage error): " << r.output;
  EXPECT_TRUE(has(r.output, "--num-shards")) << r.output;
  r = run_cli(prep(out, "--num-shards 4"), env);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto run = nlohmann::json::parse(read_file(out + "/run.json"));
  EXPECT_EQ(run["part"]["index"], 2);
  EXPECT_EQ(run["part"]["count"], 4);
  EXPECT_EQ(run["part"]["end"].get<size_t>() - run["part"]["begin"].get<size_t>(), 15u) << "a quarter of 60 inputs";
  r = run_cli(prep(scratch("safety_resubmit2"), "--shard-index 1"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.output, "--shard-index needs --num-shards")) << r.output;
  // The shipped job scripts pass the count explicitly.
  EXPECT_TRUE(has(read_file(std::string(EDGEBENCH_SOURCE_DIR) + "/deploy/slurm/prep.sbatch"), "--num-shards \"$PARTS\""));
  EXPECT_TRUE(has(read_file(std::string(EDGEBENCH_SOURCE_DIR) + "/deploy/k8s/prep-job.yaml"), "--num-shards 16"));
  EXPECT_TRUE(has(read_file(std::string(EDGEBENCH_SOURCE_DIR) + "/deploy/slurm/render.sbatch"), "--num-shards \"$PARTS\""));
  EXPECT_TRUE(has(read_file(std::string(EDGEBENCH_SOURCE_DIR) + "/deploy/k8s/render-job.yaml"), "--num-shards 16"));
}

TEST(PrepSafety, ASecondWriterIsRefusedWithTheHolderNamed) {
  const std::string out = scratch("safety_concurrent");
  // The whole corpus: long enough (~1 s) for the second run to start while the first holds the lock.
  const pid_t first = spawn_cli("prep --quiet --threads 1 --input " + kCorpus + " --out " + out, kTmp + "/safety_first.log");
  // Until it holds the lock (its start and listing come first: seconds under ASan on a busy machine).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (output_lock_holder(out).empty() && std::chrono::steady_clock::now() < deadline && waitpid(first, nullptr, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_FALSE(output_lock_holder(out).empty()) << "the first run took the lock: " << read_file(kTmp + "/safety_first.log");
  const auto second = run_cli("prep --quiet --input " + kCorpus + " --out " + out + " --resume");
  const auto merge = run_cli("merge " + out + " --out " + out);
  EXPECT_EQ(wait_cli(first), 0) << read_file(kTmp + "/safety_first.log");
  EXPECT_EQ(second.code, 1) << second.output;
  EXPECT_TRUE(has(second.output, "in use by edgebench prep, pid " + std::to_string(first))) << second.output;
  EXPECT_TRUE(has(second.output, "host ")) << second.output;
  EXPECT_EQ(merge.code, 1) << merge.output;
  EXPECT_TRUE(verify(out).empty()) << joined(verify(out));
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  EXPECT_EQ(index["samples"].get<size_t>() + lines(read_file(out + "/failures.jsonl")), list_inputs(kCorpus).size())
      << "no failure line written twice";
  EXPECT_FALSE(fs::exists(out + "/" + OutputLock::kFileName)) << "a finished run leaves no lock file";
}

TEST(PrepSafety, ResumeAcceptsTheSameInputSpelledDifferentlyAndNamesADifferentField) {
  const std::string in = scratch("safety_spelling_in");
  for (int i = 0; i < 3; ++i)
    std::ofstream(in + "/m" + std::to_string(i) + ".obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 " << i + 1 << "\nf 1 2 3\nf 1 3 4\nf 1 4 2\n";
  const std::string out = scratch("safety_spelling_out");
  ASSERT_EQ(run_cli("prep --quiet --input " + in + " --out " + out).code, 0);
  const fs::path rel = fs::path(in).lexically_relative(fs::current_path());
  for (const std::string& spelling : {in + "/", rel.string(), "./" + rel.string(), in + "/."}) {
    const auto r = run_cli("prep --quiet --input " + spelling + " --out " + out + " --resume");
    EXPECT_EQ(r.code, 0) << spelling << ": " << r.output;
  }
  expect_refusal("prep --quiet --input " + in + " --out " + out + " --resume --points 100", 1,
                 "config.points: 8192 in the folder, 100 now");
  expect_refusal("prep --quiet --input " + kCorpus + " --out " + out + " --resume", 1, "input: ");
}

// A file name that is not UTF-8 is kept byte for byte, the duplicate of it names it, and every
// input is a sample or a failure line; render writes its index and failure log too.
TEST(PrepSafety, NonUtf8FileNamesAreKeptExactly) {
  const std::string in = scratch("safety_latin1");
  const std::string latin1 = std::string("caf\xe9") + "_first.obj", bad = std::string("\xff\xfe") + "garbage.obj";
  const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n";
  std::ofstream(in + "/" + latin1) << mesh;
  std::ofstream(in + "/copy.obj") << mesh;  // a later duplicate of the Latin-1 one
  std::ofstream(in + "/" + bad) << "not a mesh";
  const std::string out = scratch("safety_latin1_out");
  const auto r = run_cli("prep --quiet --points 64 --input " + in + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto index = nlohmann::json::parse(read_file(out + "/index.json"));
  const std::string failures = read_file(out + "/failures.jsonl");
  EXPECT_EQ(index["samples"], 1) << failures;
  EXPECT_EQ(index["samples"].get<size_t>() + lines(failures), 3u) << failures;
  std::istringstream log(failures);
  for (std::string line; std::getline(log, line);) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(fs::exists(name_field(j, "path"))) << "the failure log names a file that exists: " << line;
    if (j["stage"] == "dedupe") {
      EXPECT_EQ(j["reason"], "exact duplicate of caf\\xe9_first.obj") << line;
      EXPECT_EQ(j["duplicate"], "exact") << line;
    }
  }
  const auto sample = nlohmann::json::parse(read_file(out + "/samples.jsonl"));
  EXPECT_EQ(name_field(sample, "uid"), latin1);
  EXPECT_EQ(name_field(sample, "path"), in + "/" + latin1);
  for (const auto& m : read_shard(out + "/shard-000000.tar"))
    if (m.name.size() > 5 && m.name.compare(m.name.size() - 5, 5, ".json") == 0) {
      EXPECT_EQ(name_field(nlohmann::json::parse(m.data), "uid"), latin1);
    }
  EXPECT_TRUE(verify(out).empty()) << joined(verify(out));

  const std::string render_out = scratch("safety_latin1_render");
  const auto rr = run_cli("render --quiet --views front --res 32 --input " + in + " --out " + render_out);
  EXPECT_EQ(rr.code, 0) << rr.output;
  const auto objects = nlohmann::json::parse(read_file(render_out + "/index.json"))["objects"];
  std::set<std::string> uids;
  for (const auto& o : objects) uids.insert(name_field(o, "uid"));
  EXPECT_TRUE(uids.count(latin1)) << objects.dump();
  EXPECT_EQ(objects.size() + lines(read_file(render_out + "/failures.jsonl")), 3u);
  const auto failure = nlohmann::json::parse(read_file(render_out + "/failures.jsonl"));
  EXPECT_EQ(name_field(failure, "path"), in + "/" + bad);
}

TEST(PrepSafety, BinsAboveTheInt16RangeAreRefusedEverywhere) {
  const std::string cfg = kTmp + "/safety_bins.json";
  std::ofstream(cfg) << R"({"bins": 32763})";
  expect_refusal("prep --quiet --input " + small_input().manifest + " --out " + scratch("safety_bins") + " --config " + cfg, 1,
                 "bins must lie in 2..32762");
  std::ofstream(cfg, std::ios::trunc) << R"({"bins": 32762, "points": 16})";
  const std::string out = scratch("safety_bins");
  const auto r = run_cli("prep --quiet --input " + small_input().manifest + " --out " + out + " --config " + cfg);
  EXPECT_EQ(r.code, 0) << "the largest bins whose ids fit int16: " << r.output;
  int64_t largest = 0;
  for (const auto& m : read_shard(out + "/shard-000000.tar"))
    if (has(m.name, ".tokens.npy"))
      for (int64_t t : parse_npy_integers(m.data, m.name)) {
        ASSERT_GE(t, 0) << "no wrapped negative ids";
        largest = std::max(largest, t);
      }
  EXPECT_GT(largest, 20000) << "fine bins do reach high ids";
  const std::string obj = kTmp + "/safety_bins.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  expect_refusal("tokenize --bins 40000 " + obj + " --out " + kTmp + "/safety_bins_tokens.npy", 2, "32762");
}

TEST(PrepSafety, EveryInputFailingExitsThree) {
  const std::string in = scratch("safety_all_bad");
  std::ofstream(in + "/a.obj") << "garbage";
  std::ofstream(in + "/b.ply") << "garbage";
  auto r = run_cli("prep --quiet --input " + in + " --out " + scratch("safety_all_bad_out"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(has(r.output, "2 of 2 inputs failed")) << r.output;
  EXPECT_TRUE(has(r.output, "load: cannot read")) << "the reasons are summarized: " << r.output;
  std::ofstream(in + "/c.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  r = run_cli("prep --quiet --points 16 --input " + in + " --out " + scratch("safety_all_bad_out"));
  EXPECT_EQ(r.code, 0) << "2 of 3 failed: below the default (every input) " << r.output;
  r = run_cli("prep --quiet --points 16 --max-failure-rate 0.5 --input " + in + " --out " + scratch("safety_all_bad_out"));
  EXPECT_EQ(r.code, 3) << r.output;
  r = run_cli("render --quiet --views front --res 16 --input " + in + "/a.obj --out " + scratch("safety_all_bad_render"));
  EXPECT_EQ(r.code, 3) << r.output;
}

TEST(PrepSafety, ASymlinkLeavingTheInputFolderIsRefusedUnlessAllowed) {
  const std::string outside = scratch("safety_outside"), in = scratch("safety_links");
  const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(outside + "/secret.obj") << mesh;
  std::ofstream(in + "/own.obj") << "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n";
  fs::create_symlink(outside + "/secret.obj", in + "/leaves.obj");
  fs::create_symlink("own.obj", in + "/stays.obj");
  auto r = run_cli("prep --quiet --points 16 --input " + in + " --out " + scratch("safety_links_out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string failures = read_file(kTmp + "/safety_links_out/failures.jsonl");
  EXPECT_TRUE(has(failures, "leaves.obj") && has(failures, "a symlink leading out of the input folder")) << failures;
  EXPECT_TRUE(has(failures, "stays.obj") && has(failures, "duplicate of own.obj")) << "a link inside is read: " << failures;
  r = run_cli("prep --quiet --points 16 --follow-symlinks --input " + in + " --out " + scratch("safety_links_out2"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(has(read_file(kTmp + "/safety_links_out2/failures.jsonl"), "leaves.obj"));
  r = run_cli("render --quiet --views front --res 16 --input " + in + " --out " + scratch("safety_links_render"));
  EXPECT_TRUE(has(read_file(kTmp + "/safety_links_render/failures.jsonl"), "a symlink leading out")) << r.output;
}

// 20,000 nested nodes crashed assimp; a GLB whose JSON chunk claims 4 GB made it allocate for
// minutes. Both are refused before assimp in every command, and stats keeps its table when a
// loader crashes.
TEST(PrepSafety, HostileGltfIsRefusedQuicklyByEveryCommand) {
  const std::string dir = scratch("safety_gltf");
  {
    std::string nodes;
    for (int i = 0; i < 19999; ++i) nodes += "{\"children\":[" + std::to_string(i + 1) + "]},";
    nodes += "{\"mesh\":0}";
    std::ofstream(dir + "/deep.gltf") << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[)" << nodes
                                      << R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                                      << R"("buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],)"
                                      << R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
                                      << R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]})";
  }
  {
    static const char header[] = "glTF\x02\0\0\0\xbe\0\0\0\xf0\xff\xff\xffJSON{\"asset\":{\"version\":\"2.0\"}}";
    std::string glb(header, sizeof header - 1);
    glb.resize(190, ' ');
    std::ofstream(dir + "/huge.glb", std::ios::binary) << glb;
  }
  std::ofstream(dir + "/good.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto start = std::chrono::steady_clock::now();
  expect_refusal("tokenize " + dir + "/deep.gltf --out " + kTmp + "/safety_deep.json", 1, "node hierarchy deeper than 1000 levels");
  expect_refusal("tokenize " + dir + "/huge.glb --out " + kTmp + "/safety_huge.json", 1,
                 "JSON chunk declares 4294967280 bytes but the file has 190");
  const auto r = run_cli("stats --tokenizer edgerunner --timing-seconds 0.01 --input " + dir, "EDGEBENCH_LOAD_WORKER_FAULT=crash:good.obj ");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "3 files, 0 meshes tokenized, 3 skipped")) << r.output;
  EXPECT_TRUE(has(r.output, "the loader helper crashed")) << "a crash costs one input in stats too: " << r.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 60.0);
}

// glTF 1.0 keys nodes by name and may give its version as a number: the structure checks
// read it (a deep named chain is refused) without refusing a well-formed one.
TEST(PrepSafety, GltfOneIsCheckedByNameNotRefused) {
  const std::string dir = scratch("safety_gltf1");
  std::ofstream(dir + "/flat.gltf") << R"({"asset":{"version":1},"scene":"s","scenes":{"s":{"nodes":["a"]}},)"
                                    << R"("nodes":{"a":{"children":["b"]},"b":{}},"buffers":{"x":{"byteLength":999999,"uri":"x.bin"}}})";
  std::string chain;
  for (int i = 0; i < 1500; ++i) chain += "\"n" + std::to_string(i) + "\":{\"children\":[\"n" + std::to_string(i + 1) + "\"]},";
  std::ofstream(dir + "/deep.gltf") << R"({"asset":{"version":"1.0"},"nodes":{)" << chain << R"("n1500":{}}})";
  std::string flat, deep;
  try { load_mesh(dir + "/flat.gltf"); } catch (const MeshError& e) { flat = e.what(); }
  try { load_mesh(dir + "/deep.gltf"); } catch (const MeshError& e) { deep = e.what(); }
  EXPECT_FALSE(has(flat, "node") || has(flat, "malformed glTF") || has(flat, "declares")) << "assimp's to judge: " << flat;
  EXPECT_TRUE(has(deep, "node hierarchy deeper than 1000 levels")) << deep;
}

TEST(PrepSafety, VerifyFindsStrayDamagedAndMissingPieces) {
  const std::string out = scratch("safety_verify");
  ASSERT_EQ(run_cli(prep(out)).code, 0);
  auto r = run_cli("verify " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  auto expect_problem = [&](const std::string& what, const std::string& text) {
    const auto problems = verify(out);
    EXPECT_TRUE(has(joined(problems), text)) << what << ":\n" << joined(problems);
    EXPECT_EQ(run_cli("verify " + out).code, 1) << what;
  };
  fs::copy_file(out + "/shard-000000.tar", out + "/shard-000099.tar");
  expect_problem("a stray shard", "shard-000099.tar: not listed in index.json");
  fs::remove(out + "/shard-000099.tar");
  std::string bytes = read_file(out + "/shard-000001.tar");
  bytes[bytes.size() / 2] ^= 1;  // one flipped bit, same size
  std::ofstream(out + "/shard-000001.tar", std::ios::binary | std::ios::trunc) << bytes;
  expect_problem("a flipped bit", "shard-000001.tar: checksum differs");
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream(out + "/shard-000001.tar", std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_TRUE(verify(out).empty()) << joined(verify(out));
  const std::string failures = read_file(out + "/failures.jsonl");
  ASSERT_GE(lines(failures), 1u);
  std::ofstream(out + "/failures.jsonl", std::ios::trunc) << failures.substr(0, failures.rfind('\n', failures.size() - 2) + 1);
  expect_problem("a lost failure line", "inputs are neither a sample nor a failure-log line");
}

// Makes OUT look like a run an earlier version started and a kill ended after two shards:
// `keys` removed from run.json's config, the journal cut to its first two lines (without
// shard checksums when `drop_checksums`, as 0.1 wrote them), later shards and index.json gone.
void as_killed_earlier_run(const std::string& out, const std::vector<std::string>& keys, bool drop_checksums) {
  auto run = nlohmann::json::parse(read_file(out + "/run.json"));
  for (const std::string& key : keys) {
    ASSERT_TRUE(run["config"].contains(key)) << key;
    run["config"].erase(key);
  }
  std::ofstream(out + "/run.json", std::ios::trunc) << run.dump(2);
  std::istringstream journal(read_file(out + "/journal.jsonl"));
  std::string kept, line;
  for (int n = 0; n < 2 && std::getline(journal, line); ++n) {
    auto j = nlohmann::json::parse(line);
    if (drop_checksums) j.erase("xxh3");
    kept += j.dump() + "\n";
  }
  std::ofstream(out + "/journal.jsonl", std::ios::trunc) << kept;
  fs::remove(out + "/index.json");
  for (int n = 3; fs::exists(out + "/" + "shard-00000" + std::to_string(n) + ".tar"); ++n)  // a kill leaves at most
    fs::remove(out + "/" + "shard-00000" + std::to_string(n) + ".tar");                     // shard 2 unjournalled
}

// A run started by edgebench 0.1 (no shard checksums in its journal, no follow_symlinks in
// run.json) and killed after two shards resumes, verifies and equals one run of this version.
TEST(PrepSafety, ARunOfTheEarlierVersionResumesAndVerifies) {
  const std::string out = scratch("safety_old");
  ASSERT_EQ(run_cli(prep(out)).code, 0);
  as_killed_earlier_run(out, {"follow_symlinks"}, true);
  const auto r = run_cli(prep(out, "--resume"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(verify(out).empty()) << joined(verify(out));
  EXPECT_TRUE(training_set(out) == reference_set());
}

// A re-submitted job after an upgrade: the folder was started by a version without the orient
// and near_duplicates keys (it kept every winding and deduped exact copies only). Resumed with
// the same command, it goes on as it began, and equals one run with those settings; a config
// that asks for another value of such a key is refused by name instead of mixing the two.
TEST(PrepSafety, AFolderOfAnEarlierVersionGoesOnAsItBeganAfterAnUpgrade) {
  const std::string dir = scratch("safety_upgrade");
  const std::string before = dir + "/before.json", outward = dir + "/outward.json";
  std::ofstream(before) << R"({"shard_max_samples": 7, "points": 256, "orient": "keep", "near_duplicates": false})";
  std::ofstream(outward) << R"({"shard_max_samples": 7, "points": 256, "orient": "outward"})";
  const std::string whole = dir + "/whole", resumed = dir + "/resumed", refused = dir + "/refused";
  ASSERT_EQ(run_cli(prep(whole, "", before)).code, 0);
  ASSERT_FALSE(training_set(whole) == reference_set()) << "these inputs must tell the settings apart";
  for (const std::string& out : {resumed, refused}) {
    ASSERT_EQ(run_cli(prep(out, "", before)).code, 0);
    as_killed_earlier_run(out, {"orient", "near_duplicates"}, false);
  }
  const auto r = run_cli(prep(resumed, "--resume"));  // today's defaults: orient outward, near_duplicates on
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "started by an earlier version; it goes on as it began: near_duplicates = false, orient = \"keep\""))
      << r.output;
  EXPECT_TRUE(verify(resumed).empty()) << joined(verify(resumed));
  EXPECT_TRUE(training_set(resumed) == training_set(whole));
  const auto files = snapshot(refused);
  const auto no = run_cli(prep(refused, "--resume", outward));
  EXPECT_EQ(no.code, 1) << no.output;
  EXPECT_TRUE(has(no.output, "which ran without config key 'orient' (as orient = \"keep\"); it cannot resume with orient = \"outward\""))
      << no.output;
  EXPECT_EQ(snapshot(refused), files);
}

// Random sequences of what happens on a cluster: fresh runs into old folders, kill -9, two
// resumes at once, merges of random splits, merges that fail. After each step either the
// command failed and the folder is as before, or `verify` passes and the training set equals
// one uninterrupted run's.
TEST(PrepSafety, RandomInterleavingsNeverLoseDuplicateOrCorruptSamples) {
  const TrainingSet& want = reference_set();
  std::mt19937 rng(20261215);
  std::vector<std::string> pool;
  for (int i = 0; i < 3; ++i) pool.push_back(scratch("safety_pool_" + std::to_string(i)));
  auto pick = [&](size_t n) { return size_t(rng() % n); };
  auto good = [&](const std::string& out, const std::string& step) {
    const auto problems = verify(out);
    EXPECT_TRUE(problems.empty()) << step << ":\n" << joined(problems);
    if (problems.empty()) {
      EXPECT_TRUE(training_set(out) == want) << step;
    }
  };
  int ran[5] = {};
  for (int step = 0; step < 16; ++step) {
    const std::string out = pool[pick(pool.size())];
    const int op = int(pick(5));
    ++ran[op];
    const std::string name = "step " + std::to_string(step) + " op " + std::to_string(op) + " on " + out;
    if (op == 0) {  // a fresh run: refused unless the folder is empty
      const auto before = snapshot(out);
      const auto r = run_cli(prep(out));
      if (r.code == 0) good(out, name);
      else EXPECT_EQ(snapshot(out), before) << name << ": " << r.output;
    } else if (op == 1) {  // kill -9 at a random point, then resume
      const pid_t pid = spawn_cli(prep(out, "--resume"), kTmp + "/safety_killed.log");
      std::this_thread::sleep_for(std::chrono::milliseconds(20 + pick(300)));
      kill(pid, SIGKILL);
      wait_cli(pid);
      const auto r = run_cli(prep(out, "--resume"));
      ASSERT_EQ(r.code, 0) << name << ": " << r.output;
      good(out, name);
    } else if (op == 2) {  // two resumes at once: one may be refused, never both half-done
      const pid_t a = spawn_cli(prep(out, "--resume"), kTmp + "/safety_a.log");
      const auto b = run_cli(prep(out, "--resume"));
      const int code_a = wait_cli(a);
      EXPECT_TRUE(code_a == 0 || code_a == 1) << name;
      EXPECT_TRUE(b.code == 0 || has(b.output, "in use by")) << name << ": " << b.output;
      if (code_a == 1) {
        EXPECT_TRUE(has(read_file(kTmp + "/safety_a.log"), "in use by")) << name;
      }
      if (code_a == 0 || b.code == 0) good(out, name);
    } else {  // a merge of a random split; op 4 damages one part first
      const size_t k = 1 + pick(4);
      std::string parts;
      for (size_t i = 0; i < k; ++i) {
        const std::string part = scratch("safety_split_" + std::to_string(i));
        ASSERT_EQ(run_cli(prep(part, "--shard-index " + std::to_string(i) + " --num-shards " + std::to_string(k))).code, 0);
        parts += " " + part;
      }
      if (op == 4) {
        const std::string victim = kTmp + "/safety_split_" + std::to_string(pick(k)) + "/shard-000000.tar";
        std::ofstream(victim, std::ios::binary | std::ios::trunc) << "torn";
      }
      // Into a new folder, or into the one an earlier merge wrote (refused, and left as it was).
      const std::string target = kTmp + "/safety_merge_target";
      if (pick(2)) fs::remove_all(target);
      const auto before = snapshot(target);
      const auto r = run_cli("merge" + parts + " --out " + target);
      if (r.code == 0) good(target, name + " (merge of " + std::to_string(k) + ")");
      else EXPECT_EQ(snapshot(target), before) << name << ": " << r.output;
      if (op == 4) {
        EXPECT_NE(r.code, 0) << name << ": a damaged part was merged";
      }
    }
  }
  for (int op = 0; op < 5; ++op) EXPECT_GT(ran[op], 0) << "the seed's sequence exercises op " << op;
}

}  // namespace
}  // namespace edgebench
