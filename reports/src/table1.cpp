// Table 1: tokenizers side by side on one corpus, with the paper's published rows.
#include "edgebench/reports/table1.h"

#include <sys/utsname.h>

#include <algorithm>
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
  double ratio, subsequences, meshes_per_second;
};
// EdgeRunner paper (ICLR 2025), Table 1, on its Objaverse test set (SPEC 5).
constexpr Published kPublished[] = {{"amt", 0.462, 199.5, 8.6}, {"edgerunner", 0.474, 54.7, 25.2}};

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
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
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
  for (const auto& p : kPublished)
    j["published"][p.tokenizer] = {{"compression_ratio", p.ratio}, {"subsequences_mean", p.subsequences},
                                   {"meshes_per_second", p.meshes_per_second},
                                   {"source", "EdgeRunner paper, Table 1, Objaverse test set"}};

  std::string md = "# Table 1: tokenizer comparison\n\nCorpus: `" + o.input + "`, " + std::to_string(corpus.meshes.size()) +
                   " meshes (" + std::to_string(corpus.skipped.size()) + " inputs skipped), faces per mesh: median " +
                   fixed(j["corpus"]["face_count"].is_null() ? 0 : j["corpus"]["face_count"]["median"].get<double>(), 0) +
                   ". Machine: " + cpu_model() + ", encoding on 1 thread.\n\n" + format_input_quality(quality) + "\n";
  md += "| Method | Compression ratio (mean) | Compression ratio (total) | #Sub-sequences | Speed (meshes/s) | Speed (faces/s) | Round trip |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const auto& s : stats)
    md += "| " + std::string(tokenizer_name(s.kind)) + " (measured) | " + pct(s.compression_ratio_mean) + " | " +
          pct(s.compression_ratio_total) + " | " + fixed(s.subsequences_mean, 1) + " | " + fixed(s.meshes_per_second, 0) +
          " | " + fixed(s.faces_per_second, 0) + " | " + fixed(s.roundtrip_exact_rate, 4) + " |\n";
  for (const auto& p : kPublished)
    md += "| " + std::string(p.tokenizer) + " (published, paper) | " + pct(p.ratio) + " | | " + fixed(p.subsequences, 1) +
          " | " + fixed(p.meshes_per_second, 1) + " | | |\n";
  md += "\nMeasured rows: this corpus, this machine. Published rows: the paper's Objaverse test set; not comparable "
        "number for number.\n";

  std::string html = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>edgebench Table 1</title>"
                     "<style>body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse}"
                     "td,th{border:1px solid #999;padding:4px 8px;text-align:right}td:first-child{text-align:left}"
                     ".published{color:#666;font-style:italic}figure{display:inline-block;margin:0 1em 1em 0}</style>"
                     "</head><body><h1>Table 1: tokenizer comparison</h1>";
  html += "<p>Corpus <code>" + html_escape(o.input) + "</code>: " + std::to_string(corpus.meshes.size()) + " meshes, " +
          std::to_string(corpus.skipped.size()) + " inputs skipped. Machine: " + html_escape(cpu_model()) + ", " +
          std::to_string(std::thread::hardware_concurrency()) + " cores; encoding timed on 1 thread.</p><p id=\"input-quality\">" +
          html_escape(format_input_quality(quality)) + "</p>";
  html += "<table id=\"table1\"><thead><tr><th>Method</th><th>Compression ratio (mean)</th><th>Compression ratio (total)</th>"
          "<th>#Sub-sequences</th><th>Speed (meshes/s)</th><th>Speed (faces/s)</th><th>Round trip</th></tr></thead><tbody>";
  for (const auto& s : stats)
    html += "<tr><td>" + std::string(tokenizer_name(s.kind)) + " (measured)</td><td>" + pct(s.compression_ratio_mean) +
            "</td><td>" + pct(s.compression_ratio_total) + "</td><td>" + fixed(s.subsequences_mean, 1) + "</td><td>" +
            fixed(s.meshes_per_second, 0) + "</td><td>" + fixed(s.faces_per_second, 0) + "</td><td>" +
            fixed(s.roundtrip_exact_rate, 4) + "</td></tr>";
  for (const auto& p : kPublished)
    html += "<tr class=\"published\"><td>" + std::string(p.tokenizer) + " (published, paper)</td><td>" + pct(p.ratio) +
            "</td><td></td><td>" + fixed(p.subsequences, 1) + "</td><td>" + fixed(p.meshes_per_second, 1) +
            "</td><td></td><td></td></tr>";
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
  html += "<p>Compression ratio = mesh tokens / (9 F); mean of per-mesh ratios and total over the corpus. Published rows "
          "are the paper's, on its Objaverse test set.</p></body></html>\n";

  fs::create_directories(o.out_dir);
  const std::string text = j.dump(2) + "\n";
  std::ofstream(fs::path(o.out_dir) / "table1.json") << text;
  std::ofstream(fs::path(o.out_dir) / "table1.md") << md;
  std::ofstream(fs::path(o.out_dir) / "index.html") << html;
  return text;
}

}  // namespace edgebench
