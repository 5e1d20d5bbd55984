// Reports: Table 1 on real meshes, baseline comparison exit codes, the HTML in headless Chromium.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "edgebench/reports/compare.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;
using testing::process_scratch;
using testing::scratch;

// A small real corpus: the first 60 mesh files of the development corpus, linked into a folder.
std::string small_corpus() {
  static const std::string dir = [] {
    const std::string d = process_scratch("reports_corpus");
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(EDGEBENCH_CORPUS))
      if (e.is_regular_file() && (e.path().extension() == ".obj" || e.path().extension() == ".ac")) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (size_t i = 0; i < files.size() && i < 60; ++i)
      fs::create_symlink(fs::absolute(files[i]), d + "/" + std::to_string(i) + files[i].extension().string());
    return d;
  }();
  return dir;
}

std::string table1_dir() {
  static const std::string out = [] {
    const std::string o = process_scratch("reports_table1");
    // The small corpus is symlinks to corpus files: followed on purpose.
    const auto r = run_cli("report table1 --follow-symlinks --input " + small_corpus() + " --out " + o + " --timing-seconds 0.02");
    EXPECT_EQ(r.code, 0) << r.output;
    return o;
  }();
  return out;
}

TEST(Table1, MeasuredRowsForEveryTokenizerBesideThePublishedOnes) {
  ASSERT_TRUE(fs::is_directory(EDGEBENCH_CORPUS)) << "run scripts/fetch-corpus.sh";
  const auto j = nlohmann::json::parse(read_file(table1_dir() + "/table1.json"));
  for (const TokenizerInfo& info : tokenizer_table()) {
    const std::string k(info.name);
    const auto& t = j["tokenizers"][k];
    EXPECT_GT(t["compression_ratio_mean"].get<double>(), info.kind == TokenizerKind::EdgeRunnerCompact ? 0.05 : 0.15) << k;
    EXPECT_GT(t["subsequences_mean"].get<double>(), 0.0) << k;
    EXPECT_GT(t["meshes_per_second"].get<double>(), 0.0) << k;
  }
  EXPECT_LT(j["tokenizers"]["edgerunner"]["subsequences_mean"].get<double>(),
            j["tokenizers"]["amt"]["subsequences_mean"].get<double>());
  EXPECT_LT(j["tokenizers"]["edgerunner-opt"]["subsequences_mean"].get<double>(),
            j["tokenizers"]["meto"]["subsequences_mean"].get<double>());
  EXPECT_EQ(j["published"]["amt"]["subsequences_mean"], 199.5);
  EXPECT_EQ(j["published"]["edgerunner"]["compression_ratio"], 0.474);
  EXPECT_EQ(j["published"]["bpt"]["compression_ratio"], 0.25);
  EXPECT_FALSE(j["published"]["bpt"].contains("subsequences_mean")) << "no figure where the source gives none";
  // edgerunner-compact: shorter than BPT, every winding kept.
  const auto& compact = j["tokenizers"]["edgerunner-compact"];
  EXPECT_LT(compact["compression_ratio_total"].get<double>(), j["tokenizers"]["bpt"]["compression_ratio_total"].get<double>());
  EXPECT_EQ(compact["orientation_preserved_rate"], 1.0);
  EXPECT_GT(j["corpus"]["meshes"].get<size_t>(), 40u);
  EXPECT_TRUE(j["machine"].contains("cpu"));
  const std::string md = read_file(table1_dir() + "/table1.md");
  EXPECT_NE(md.find("| edgerunner (measured) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| amt (published) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| bpt (published) | 25.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("Tokens / face (pooled)"), std::string::npos) << md;
  // The input-quality summary: counts of the same meshes the table measured.
  const auto& q = j["input_quality"];
  EXPECT_EQ(q["meshes"], j["corpus"]["meshes"]);
  for (const char* k : {"watertight", "with_closed_component", "consistent", "non_manifold"})
    EXPECT_LE(q[k].get<size_t>(), q["meshes"].get<size_t>()) << k;
  EXPECT_LE(q["outward"].get<size_t>(), q["with_closed_component"].get<size_t>());
  EXPECT_GT(q["consistent"].get<size_t>(), 0u);
  EXPECT_NE(md.find("input quality: "), std::string::npos) << md;
  EXPECT_NE(read_file(table1_dir() + "/index.html").find("<p id=\"input-quality\">"), std::string::npos);
}

TEST(Table1, HtmlIsSelfContained) {
  const std::string html = read_file(table1_dir() + "/index.html");
  EXPECT_NE(html.find("<table id=\"table1\">"), std::string::npos);
  for (const char* forbidden : {"<script", "<link", "src=", "@import", "url("})
    EXPECT_EQ(html.find(forbidden), std::string::npos) << forbidden;
}

TEST(Table1, HtmlRendersInHeadlessChromiumWithoutNetwork) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "needs Debian's chromium (scripts/install-deps.sh)";
  const std::string profile = scratch("chromium_profile");
  const std::string cmd = "/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                          "--disable-background-networking --disable-component-update --disable-sync "
                          "--user-data-dir=" + profile + " --dump-dom file://" + fs::absolute(table1_dir()).string() +
                          "/index.html 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string dom;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) dom.append(buf, n);
  EXPECT_EQ(pclose(p), 0);
  EXPECT_NE(dom.find("<table id=\"table1\">"), std::string::npos) << dom.substr(0, 500);
  EXPECT_NE(dom.find("edgerunner (measured)"), std::string::npos);
  size_t plots = 0;
  for (size_t at = dom.find("<svg class=\"histogram\""); at != std::string::npos; at = dom.find("<svg class=\"histogram\"", at + 1)) ++plots;
  EXPECT_EQ(plots, 1 + 2 * tokenizer_table().size()) << "faces, and tokens per face and sub-sequences for each tokenizer";
  EXPECT_NE(dom.find("<svg class=\"bars\""), std::string::npos) << "throughput";
}

nlohmann::json stats_like(double ratio, double subsequences, double roundtrip, double speed) {
  return {{"tokenizers",
           {{"edgerunner",
             {{"compression_ratio_mean", ratio}, {"compression_ratio_total", ratio}, {"subsequences_mean", subsequences},
              {"roundtrip_exact_rate", roundtrip}, {"orientation_preserved_rate", 1.0}, {"meshes_per_second", speed}}},
            {"amt",
             {{"compression_ratio_mean", 0.56}, {"compression_ratio_total", 0.5}, {"subsequences_mean", 80.0},
              {"roundtrip_exact_rate", 1.0}, {"orientation_preserved_rate", nullptr}, {"meshes_per_second", 5e4}}}}}};
}

TEST(Compare, ExitCodesFollowTheRules) {
  const std::string base = stats_like(0.50, 20, 1.0, 2e4).dump();
  EXPECT_EQ(compare_json_reports(base, base, "").exit_code, 0) << "equal";
  EXPECT_EQ(compare_json_reports(base, stats_like(0.49, 18, 1.0, 3e4).dump(), "").exit_code, 0) << "better";
  const CompareResult worse = compare_json_reports(base, stats_like(0.52, 20, 1.0, 2e4).dump(), "");
  EXPECT_EQ(worse.exit_code, 1);
  EXPECT_NE(worse.markdown.find("REGRESSION"), std::string::npos) << worse.markdown;
  EXPECT_EQ(compare_json_reports(base, stats_like(0.50, 25, 1.0, 2e4).dump(), "").exit_code, 1) << "sub-sequences";
  EXPECT_EQ(compare_json_reports(base, stats_like(0.50, 20, 0.99, 2e4).dump(), "").exit_code, 1) << "round trip";
  EXPECT_EQ(compare_json_reports(base, stats_like(0.50, 20, 1.0, 1e3).dump(), "").exit_code, 0) << "speed is not gated";
  EXPECT_EQ(compare_json_reports(base, stats_like(0.5009, 20, 1.0, 2e4).dump(), "").exit_code, 0) << "within tolerance";
  const std::string rules = R"({"rules": [{"path": "tokenizers.*.meshes_per_second", "better": "higher", "relative": 0.1}]})";
  EXPECT_EQ(compare_json_reports(base, stats_like(0.60, 20, 1.0, 1e3).dump(), rules).exit_code, 1) << "custom rules replace the defaults";
  EXPECT_EQ(compare_json_reports(base, "{not json", "").exit_code, 2);
  EXPECT_EQ(compare_json_reports(base, R"({"tokenizers": {}})", "").exit_code, 2) << "missing field";
  EXPECT_EQ(compare_json_reports(base, base, R"({"rules": [{"path": "x", "better": "sideways"}]})").exit_code, 2);
}

TEST(Compare, TheCliExitsWithTheResult) {
  const std::string dir = scratch("compare_cli");
  std::ofstream(dir + "/base.json") << stats_like(0.50, 20, 1.0, 2e4).dump();
  std::ofstream(dir + "/worse.json") << stats_like(0.55, 20, 1.0, 2e4).dump();
  EXPECT_EQ(run_cli("report compare --baseline " + dir + "/base.json --current " + dir + "/base.json").code, 0);
  const auto r = run_cli("report compare --baseline " + dir + "/base.json --current " + dir + "/worse.json --json " + dir + "/r.json");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir + "/r.json"))["status"], "regression");
  EXPECT_EQ(run_cli("report compare --baseline " + dir + "/nope.json --current " + dir + "/base.json").code, 2);
}

}  // namespace
}  // namespace edgebench
