// Table 1: tokenizers side by side on one corpus, with the paper's published rows.
#include "edgebench/reports/table1.h"

#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "edgebench/metrics/input_quality.h"
#include <thread>

#include "edgebench/core/mesh.h"
#include "svg.h"

namespace edgebench {
namespace fs = std::filesystem;
using nlohmann::json;
using reports::html_escape;

namespace {

struct Published {
  const char* tokenizer;
  double ratio, subsequences, meshes_per_second;  // NaN where the source gives none
  const char* source;
};
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
// What the tokenizers' authors published. EdgeRunner paper (ICLR 2025), Table 1, on its
// Objaverse test set (SPEC 5); BPT's README (whaohan/bpt README.md, line 20): "reducing their
// length by approximately 75% compared to the original sequences" (9 coordinates a face).
constexpr Published kPublished[] = {
    {"amt", 0.462, 199.5, 8.6, "EdgeRunner paper, Table 1, Objaverse test set"},
    {"edgerunner", 0.474, 54.7, 25.2, "EdgeRunner paper, Table 1, Objaverse test set"},
    {"bpt", 0.25, kNone, kNone, "BPT README (whaohan/bpt): about 75% shorter than 9 coordinates a face"},
};

// One line of the table, measured or published: empty cells where a figure does not exist.
struct Row {
  std::string method;
  bool published = false;
  double ratio_mean = kNone, ratio_total = kNone, tokens_per_face = kNone, subsequences = kNone, winding = kNone,
         roundtrip = kNone, meshes_per_second = kNone, faces_per_second = kNone;
};
constexpr const char* kColumns[] = {"Method", "Compression ratio (mean)", "Compression ratio (pooled)", "Tokens / face (pooled)",
                                    "#Sub-sequences or patches", "Winding kept", "Round trip", "Speed (meshes/s)", "Speed (faces/s)"};

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

json percentiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[size_t(q * double(v.size() - 1))]; };
  return {{"min", v.front()}, {"p25", at(0.25)}, {"median", at(0.5)}, {"p75", at(0.75)}, {"max", v.back()}};
}

std::string pct(double r) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * r);
  return b;
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::vector<std::string> cells(const Row& r) {
  auto percent = [](double v) { return std::isnan(v) ? std::string() : pct(v); };
  return {r.method + (r.published ? " (published)" : " (measured)"), percent(r.ratio_mean), percent(r.ratio_total),
          fixed(r.tokens_per_face, 2), fixed(r.subsequences, 1), percent(r.winding), fixed(r.roundtrip, 4),
          fixed(r.meshes_per_second, r.published ? 1 : 0), fixed(r.faces_per_second, 0)};
}

std::vector<Row> table_rows(const std::vector<TokenizerStats>& stats) {
  std::vector<Row> rows;
  for (const auto& s : stats) {
    Row r;
    r.method = std::string(tokenizer_name(s.kind));
    r.ratio_mean = s.compression_ratio_mean, r.ratio_total = s.compression_ratio_total;
    if (s.faces_total) r.tokens_per_face = double(s.tokens_total) / double(s.faces_total);
    r.subsequences = s.subsequences_mean;
    if (s.orientation_preserved_rate) r.winding = *s.orientation_preserved_rate;
    r.roundtrip = s.roundtrip_exact_rate, r.meshes_per_second = s.meshes_per_second, r.faces_per_second = s.faces_per_second;
    rows.push_back(r);
  }
  for (const auto& p : kPublished) {
    Row r;
    r.method = p.tokenizer, r.published = true, r.ratio_mean = p.ratio, r.subsequences = p.subsequences,
    r.meshes_per_second = p.meshes_per_second;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

std::string write_table1(const Corpus& corpus, const Table1Options& o) {
  std::vector<TokenizerStats> stats;
  for (TokenizerKind k : o.tokenizers) stats.push_back(measure_tokenizer(k, corpus, {o.timing_seconds}));
  std::vector<double> faces;
  for (const auto& m : corpus.meshes) faces.push_back(double(m.mesh.quantized.face_count()));
  utsname u{};
  uname(&u);

  json j;
  j["corpus"] = {{"input", o.input}, {"meshes", corpus.meshes.size()}, {"skipped", corpus.skipped.size()},
                 {"face_count", percentiles(faces)}};
  const InputQuality quality = input_quality(corpus);
  j["input_quality"] = input_quality_json(quality);
  j["machine"] = {{"cpu", cpu_model()}, {"cores", std::thread::hardware_concurrency()},
                  {"system", std::string(u.sysname) + " " + u.release}};
  j["threads"] = {{"encode", 1}, {"load", o.threads}};
  j["measure"] = {{"ratio", "mean of per-mesh tokens / (9 F)"}, {"ratio_total", "all tokens / (9 * all F)"},
                  {"sub-sequences", "B tokens per mesh (AMT: separators + 1)"},
                  {"speed", "encode alone, one thread, meshes already prepared"}};
  for (const auto& s : stats) j["tokenizers"][std::string(tokenizer_name(s.kind))] = tokenizer_stats_json(s);
  for (const auto& p : kPublished) {
    json& row = j["published"][p.tokenizer];
    row = {{"compression_ratio", p.ratio}, {"source", p.source}};
    if (!std::isnan(p.subsequences)) row["subsequences_mean"] = p.subsequences;
    if (!std::isnan(p.meshes_per_second)) row["meshes_per_second"] = p.meshes_per_second;
  }
  const std::vector<Row> rows = table_rows(stats);

  std::string md = "# Table 1: tokenizer comparison\n\nCorpus: `" + o.input + "`, " + std::to_string(corpus.meshes.size()) +
                   " meshes (" + std::to_string(corpus.skipped.size()) + " inputs skipped), faces per mesh: median " +
                   fixed(j["corpus"]["face_count"].is_null() ? 0 : j["corpus"]["face_count"]["median"].get<double>(), 0) +
                   ". Machine: " + cpu_model() + ", encoding on 1 thread.\n\n" + format_input_quality(quality) + "\n";
  for (const char* c : kColumns) md += std::string("| ") + c + " ";
  md += "|\n";
  for (size_t i = 0; i < std::size(kColumns); ++i) md += "|---";
  md += "|\n";
  for (const Row& r : rows) {
    for (const std::string& c : cells(r)) md += "| " + c + " ";
    md += "|\n";
  }
  md += "\nMeasured rows: this corpus, this machine; each tokenizer on its own input (AMT, BPT, DeepMesh prepare their own; "
        "fixed-bin tokenizers at their bins), so F differs between rows. Published rows: ";
  for (const auto& p : kPublished) md += std::string(p.tokenizer) + ": " + p.source + "; ";
  md += "not comparable number for number.\n";

  std::string html = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>edgebench Table 1</title>"
                     "<style>body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse}"
                     "td,th{border:1px solid #999;padding:4px 8px;text-align:right}td:first-child{text-align:left}"
                     ".published{color:#666;font-style:italic}figure{display:inline-block;margin:0 1em 1em 0}</style>"
                     "</head><body><h1>Table 1: tokenizer comparison</h1>";
  html += "<p>Corpus <code>" + html_escape(o.input) + "</code>: " + std::to_string(corpus.meshes.size()) + " meshes, " +
          std::to_string(corpus.skipped.size()) + " inputs skipped. Machine: " + html_escape(cpu_model()) + ", " +
          std::to_string(std::thread::hardware_concurrency()) + " cores; encoding timed on 1 thread.</p><p id=\"input-quality\">" +
          html_escape(format_input_quality(quality)) + "</p>";
  html += "<table id=\"table1\"><thead><tr>";
  for (const char* c : kColumns) html += std::string("<th>") + c + "</th>";
  html += "</tr></thead><tbody>";
  for (const Row& r : rows) {
    html += r.published ? "<tr class=\"published\">" : "<tr>";
    for (const std::string& c : cells(r)) html += "<td>" + html_escape(c) + "</td>";
    html += "</tr>";
  }
  html += "</tbody></table><h2>Distributions</h2>";
  html += "<figure>" + reports::svg_histogram(faces, 20, "faces per mesh", "faces") + "</figure>";
  for (const auto& s : stats) {
    const std::string name(tokenizer_name(s.kind));
    html += "<figure>" + reports::svg_histogram(s.per_mesh_tokens_per_face, 20, name + ": tokens per face", "tokens / face") + "</figure>";
    std::vector<double> sub(s.per_mesh_subsequences.begin(), s.per_mesh_subsequences.end());
    html += "<figure>" + reports::svg_histogram(sub, 20, name + ": sub-sequences per mesh", "sub-sequences") + "</figure>";
  }
  std::vector<std::string> labels;
  std::vector<double> speed;
  for (const auto& s : stats) labels.emplace_back(tokenizer_name(s.kind)), speed.push_back(s.faces_per_second / 1e6);
  html += "<h2>Throughput</h2><figure>" + reports::svg_bars(labels, speed, "encode speed, one thread", "M faces/s") + "</figure>";
  html += "<p>Compression ratio = mesh tokens / (9 F); mean of per-mesh ratios and pooled over the corpus (all tokens / "
          "(9 * all F)). Published rows: ";
  for (const auto& p : kPublished) html += html_escape(std::string(p.tokenizer) + ": " + p.source) + "; ";
  html += "not comparable number for number.</p></body></html>\n";

  fs::create_directories(o.out_dir);
  const std::string text = j.dump(2) + "\n";
  std::ofstream(fs::path(o.out_dir) / "table1.json") << text;
  std::ofstream(fs::path(o.out_dir) / "table1.md") << md;
  std::ofstream(fs::path(o.out_dir) / "index.html") << html;
  return text;
}

}  // namespace edgebench
