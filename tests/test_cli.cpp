// The edgebench command line, run as a user would.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "edgebench/load/load.h"
#include "edgebench/core/npy.h"
#include "edgebench/core/quantize.h"
#include "edgebench/core/version.h"
#include "edgebench/load/write.h"
#include "cli_runner.h"
#include "test_meshes.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;

const std::vector<int32_t> kCubeMetoRaw = {
    2, 502, 15, 502, 502, 15, 15, 15, 15, 15, 0, 15, 15, 502, 0, 15, 502, 15, 0, 502, 502, 15, 0, 502, 15, 15, 1,
    502, 502, 502, 0, 502, 15, 502, 1, 15, 15, 502, 1, 15, 502, 502, 0, 15, 502, 15, 1, 502, 502, 15, 1, 502, 502, 502};

std::string tmp(const std::string& name) {
  static const std::string dir = testing::process_scratch("cli");
  return dir + "/" + name;
}

using testing::CliRun;
CliRun run(const std::string& args) { return testing::run_cli(args); }

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string cube_obj() {
  const std::string path = tmp("cube.obj");
  write_obj(path, testing::unit_cube());
  return path;
}

// One version string: `edgebench --version`, `edgebench render --version` (its own binary),
// pyproject.toml and the version prep writes into index.json (Python's __version__: pytest).
TEST(Version, IsOneStringEverywhere) {
  const std::string want = std::string("edgebench ") + kVersion;
  for (const char* args : {"--version", "render --version"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 0) << args;
    EXPECT_EQ(r.output, want + "\n") << args;
  }
  std::ifstream pyproject(std::string(EDGEBENCH_SOURCE_DIR) + "/pyproject.toml");
  std::string line, python_version;
  while (std::getline(pyproject, line))
    if (line.rfind("version = \"", 0) == 0) python_version = line.substr(11, line.size() - 12);
  EXPECT_EQ(python_version, kVersion) << "pyproject.toml";
  const std::string out = tmp("version-prep");
  fs::remove_all(out);
  ASSERT_EQ(run("prep --quiet --input " + cube_obj() + " --out " + out).code, 0);
  EXPECT_EQ(read_json(out + "/index.json").at("version"), want);
}

// Usage errors exit 2 (README, "Exit codes"); an input that lists nothing is an error (exit 1)
// in every command that reads one, not a run that did nothing and exits 0.
TEST(Cli, UsageErrorsExitTwoAndAnEmptyInputIsAnError) {
  const std::string cube = cube_obj(), out = tmp("exit-codes");
  for (const std::string& args : {"render --input " + cube + " --out " + out + "-r --views 99",
                                  "prep --input " + cube + " --out " + out + "-p --shard-index 1",
                                  "eval --pred " + tmp("") + " --ref " + tmp("") + " --out " + out + "-e --preset chamfer",
                                  "metrics chamfer " + cube + " " + cube + " --preset chamfer"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  }
  const std::string empty = tmp("empty-folder"), manifest = tmp("empty-manifest.txt");
  fs::create_directories(empty);
  std::ofstream(manifest) << "# nothing listed\n";
  for (const std::string& args : {"prep --input " + empty + " --out " + out + "-p2", "prep --input " + manifest + " --out " + out + "-p3",
                                  "render --input " + empty + " --out " + out + "-r2", "stats --input " + empty,
                                  "report table1 --input " + empty + " --out " + out + "-t"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("nothing to do"), std::string::npos) << args << "\n" << r.output;
  }
}

// stats, report table1 and eval apply prep's symlink rule: a file of the input folder that is a
// symlink leading out of it is refused with the reason (strace showed /etc/passwd read through
// p.obj), unless --follow-symlinks.
TEST(Cli, EveryCommandThatReadsAFolderRefusesSymlinksLeavingIt) {
  const std::string in = tmp("symlink-in"), outside = tmp("symlink-outside");
  fs::remove_all(in), fs::remove_all(outside);
  fs::create_directories(in), fs::create_directories(outside);
  write_obj(in + "/a.obj", testing::unit_cube());
  write_obj(outside + "/b.obj", testing::unit_cube());
  fs::create_symlink(outside + "/b.obj", in + "/p.obj");
  CliRun r = run("stats --tokenizers edgerunner --input " + in);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("inputs: 2 files, 1 meshes tokenized, 1 skipped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a symlink leading out of the input folder"), std::string::npos) << r.output;
  r = run("stats --tokenizers edgerunner --follow-symlinks --input " + in);
  EXPECT_NE(r.output.find("inputs: 2 files, 2 meshes tokenized, 0 skipped"), std::string::npos) << r.output;
  r = run("report table1 --tokenizers edgerunner --input " + in + " --out " + tmp("symlink-table1"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(read_json(tmp("symlink-table1") + "/table1.json").dump().find("\"skipped\":1"), std::string::npos);
  const std::string refs = tmp("symlink-refs"), out = tmp("symlink-eval");
  fs::remove_all(refs), fs::remove_all(out);
  fs::create_directories(refs);
  write_obj(refs + "/a.obj", testing::unit_cube());
  write_obj(refs + "/p.obj", testing::unit_cube());
  r = run("eval --pred " + in + " --ref " + refs + " --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream rows(out + "/per_sample.jsonl");
  bool refused = false;
  for (std::string line; std::getline(rows, line);) {
    const auto row = nlohmann::json::parse(line);
    if (row.at("uid") == "p") refused = row.at("status") == "failed" && row.at("reason").get<std::string>().find("a symlink leading out") != std::string::npos;
  }
  EXPECT_TRUE(refused) << "p.obj's row is a failure naming the symlink";
  // The face cap: the cube's 12 faces over --max-faces 11 is a failed row for each pair.
  r = run("eval --follow-symlinks --max-faces 11 --pred " + in + " --ref " + refs + " --out " + out + "-cap");
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream capped(out + "-cap/per_sample.jsonl");
  size_t too_many = 0;
  for (std::string line; std::getline(capped, line);)
    too_many += nlohmann::json::parse(line).at("reason").get<std::string>().find("too many faces to score (12 > 11") != std::string::npos;
  EXPECT_EQ(too_many, 2u);
}

TEST(Cli, TokenizeMetoCubeGivesTheSpecVector) {
  const std::string out = tmp("cube_meto.json");
  const CliRun r = run("tokenize --tokenizer meto " + cube_obj() + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = read_json(out);
  std::vector<int32_t> want = kCubeMetoRaw;
  for (auto& t : want) t += 3;
  EXPECT_EQ(j["tokens"].get<std::vector<int32_t>>(), want);
  EXPECT_EQ(j["stats"]["faces"], 12);
  EXPECT_EQ(j["stats"]["subsequences"], 1);
  EXPECT_EQ(j["tokenizer"], "meto");

  ASSERT_EQ(run("tokenize --tokenizer meto --raw " + cube_obj() + " --out " + tmp("raw.json")).code, 0);
  EXPECT_EQ(read_json(tmp("raw.json"))["tokens"].get<std::vector<int32_t>>(), kCubeMetoRaw);
  // BPT's raw ids are its codes (model id - 6); tokenizers without a public numbering refuse --raw.
  ASSERT_EQ(run("tokenize --tokenizer bpt " + cube_obj() + " --out " + tmp("bpt.json")).code, 0);
  ASSERT_EQ(run("tokenize --tokenizer bpt --raw " + cube_obj() + " --out " + tmp("bpt_raw.json")).code, 0);
  std::vector<int32_t> codes = read_json(tmp("bpt.json"))["tokens"].get<std::vector<int32_t>>();
  for (auto& t : codes) t -= 6;
  EXPECT_EQ(read_json(tmp("bpt_raw.json"))["tokens"].get<std::vector<int32_t>>(), codes);
  for (const char* none : {"naive", "edgerunner-compact"}) {
    const CliRun r = run(std::string("tokenize --tokenizer ") + none + " --raw " + cube_obj() + " --out " + tmp("none.json"));
    EXPECT_EQ(r.code, 2) << none;
    EXPECT_NE(r.output.find("has no public code's numbering"), std::string::npos) << r.output;
  }

  ASSERT_EQ(run("tokenize --tokenizer meto " + cube_obj() + " --out " + tmp("cube.npy")).code, 0);
  const auto npy = read_npy_integers(tmp("cube.npy"));
  EXPECT_EQ(std::vector<int32_t>(npy.begin(), npy.end()), want);
}

TEST(Cli, DetokenizeWritesTheDecodedMesh) {
  for (const std::string tokenizer : {"edgerunner", "meto", "naive", "amt"}) {
    const std::string tokens = tmp("cube_" + tokenizer + ".json"), mesh = tmp("cube_" + tokenizer + ".ply");
    ASSERT_EQ(run("tokenize --tokenizer " + tokenizer + " " + cube_obj() + " --out " + tokens).code, 0);
    const CliRun r = run("detokenize " + tokens + " --out " + mesh);
    ASSERT_EQ(r.code, 0) << r.output;
    const Mesh m = load_mesh(mesh);
    EXPECT_EQ(m.face_count(), 12u) << tokenizer;
    const int bins = tokenizer == "amt" ? 128 : 512;
    for (float x : m.positions) {
      const int q = int(std::lround((x + 1) * bins / 2 - 0.5));
      EXPECT_FLOAT_EQ(x, dequantize_coordinate(q, bins)) << tokenizer << ": positions are bin centres";
    }
  }
}

TEST(Cli, InvalidSequenceFailsWithAClearMessage) {
  const std::string bad = tmp("bad.json");
  std::ofstream(bad) << R"({"tokenizer":"edgerunner","tokens":[5,6,7,8,9,10,11,12,13,14,3,6,7,999]})";
  const std::string mesh = tmp("bad.obj");
  fs::remove(mesh);
  CliRun r = run("detokenize " + bad + " --out " + mesh);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("invalid sequence at token 13"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("999"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(mesh));
  r = run("detokenize " + bad + " --out " + mesh + " --partial");
  EXPECT_EQ(r.code, 2);
  ASSERT_TRUE(fs::exists(mesh));
  EXPECT_EQ(load_mesh(mesh).face_count(), 1u);

  std::ofstream(tmp("notjson.json")) << "{ nope";
  r = run("detokenize " + tmp("notjson.json") + " --out " + mesh);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("notjson.json"), std::string::npos) << r.output;
}

TEST(Cli, NumbersThatDoNotFitAreRefusedNotUndefined) {
  // Found by fuzz_token_file / fuzz_config: get<int>() of 1e300 is undefined behaviour.
  std::ofstream(tmp("huge.json")) << R"({"tokens": [5, 1e30]})";
  CliRun r = run("detokenize " + tmp("huge.json") + " --out " + tmp("huge.obj"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("token 1: 1e+30 is out of range"), std::string::npos) << r.output;
  std::ofstream(tmp("frac.json")) << R"({"tokens": [5, 6.5]})";
  EXPECT_NE(run("detokenize " + tmp("frac.json") + " --out " + tmp("huge.obj")).output.find("not a whole number"), std::string::npos);
  std::ofstream(tmp("bins.json")) << R"({"bins": 1e300})";
  r = run("prep --input " + tmp("stats_in") + " --out " + tmp("never") + " --config " + tmp("bins.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("config key 'bins'"), std::string::npos) << r.output;
}

TEST(Cli, TokenizeReportsBadInput) {
  const CliRun r = run("tokenize --tokenizer edgerunner " + tmp("does-not-exist.obj") + " --out " + tmp("x.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("does-not-exist.obj: no such file"), std::string::npos) << r.output;
  EXPECT_NE(run("tokenize --tokenizer bogus " + cube_obj() + " --out " + tmp("x.json")).code, 0);
  // A file whose every face collapses: an error, not an empty token file that looks like a result.
  std::ofstream(tmp("flat.obj")) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
  fs::remove(tmp("flat.json"));
  const CliRun flat = run("tokenize " + tmp("flat.obj") + " --out " + tmp("flat.json"));
  EXPECT_EQ(flat.code, 1) << flat.output;
  EXPECT_NE(flat.output.find("nothing to tokenize"), std::string::npos) << flat.output;
  EXPECT_FALSE(fs::exists(tmp("flat.json")));
}

TEST(Cli, StatsCountsEveryInputAndWritesJson) {
  const std::string dir = tmp("stats_in");
  fs::create_directories(dir);
  write_obj(dir + "/cube.obj", testing::unit_cube());
  std::ofstream(dir + "/broken.obj") << "v 0 0 0\nl 1 1\n";
  const std::string json = tmp("stats.json");
  const CliRun r = run("stats --tokenizer amt,edgerunner,meto,naive --input " + dir + " --json " + json +
                    " --timing-seconds 0.01");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("edgerunner"), std::string::npos);
  const auto j = read_json(json);
  EXPECT_EQ(j["inputs"], 2);
  EXPECT_EQ(j["meshes"], 1);
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_NE(j["skipped"][0]["path"].get<std::string>().find("broken.obj"), std::string::npos);
  for (const char* k : {"amt", "edgerunner", "meto", "naive"}) {
    const auto& s = j["tokenizers"][k];
    for (const char* field : {"meshes", "faces_total", "compression_ratio_mean", "compression_ratio_total",
                              "subsequences_mean", "tokens_per_face_mean", "meshes_per_second", "faces_per_second",
                              "roundtrip_exact_rate", "orientation_preserved_rate"})
      EXPECT_TRUE(s.contains(field)) << k << " " << field;
    EXPECT_EQ(s["roundtrip_exact_rate"], 1.0) << k;
  }
  EXPECT_EQ(j["tokenizers"]["edgerunner"]["compression_ratio_mean"], (10.0 + 4 * 11) / (9 * 12));
  EXPECT_TRUE(j["tokenizers"]["amt"]["orientation_preserved_rate"].is_null());
  // What the input looks like (issue 16): testing::unit_cube() is closed, consistent and inside-out.
  const auto& q = j["input_quality"];
  EXPECT_EQ(q["meshes"], 1);
  EXPECT_EQ(q["watertight"], 1);
  EXPECT_EQ(q["with_closed_component"], 1);
  EXPECT_EQ(q["outward"], 0) << "its faces wind inward";
  EXPECT_EQ(q["consistent"], 1);
  EXPECT_EQ(q["non_manifold"], 0);
  EXPECT_NE(r.output.find("input quality: 1 meshes: watertight 100.0%, outward 0.0%"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace edgebench
