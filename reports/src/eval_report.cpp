#include "edgebench/reports/eval_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "edgebench/core/mesh.h"
#include "svg.h"

namespace edgebench {
namespace fs = std::filesystem;
using nlohmann::json;
using reports::html_escape;

namespace {

std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.5g", v.get<double>());
    return b;
  }
  return html_escape(v.is_string() ? v.get<std::string>() : v.dump());
}

}  // namespace

void write_eval_report(const std::string& eval_dir, const std::string& out_dir) {
  std::ifstream summary_in(fs::path(eval_dir) / "summary.json"), rows_in(fs::path(eval_dir) / "per_sample.jsonl");
  if (!summary_in || !rows_in) throw MeshError(eval_dir + ": not an eval output (summary.json, per_sample.jsonl)");
  json summary;
  std::vector<json> rows;
  try {
    summary_in >> summary;
    for (std::string line; std::getline(rows_in, line);)
      if (!line.empty()) rows.push_back(json::parse(line));
  } catch (const json::exception& e) {
    throw MeshError(eval_dir + ": unreadable eval output: " + e.what());
  }
  // Worst first: failures, then by descending Chamfer.
  auto chamfer = [](const json& r) {
    return r.contains("metrics") ? r["metrics"]["chamfer"].get<double>() : std::numeric_limits<double>::infinity();
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const json& a, const json& b) { return chamfer(a) > chamfer(b); });

  std::string html = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>edgebench eval</title>"
                     "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
                     "td,th{border:1px solid #999;padding:3px 6px}tr.failed{background:#fdd}"
                     "figure{display:inline-block;margin:0 1em 1em 0}</style></head><body><h1>Eval</h1>";
  const json& p = summary["preset"];
  html += "<p>Preset <b>" + cell(p["name"]) + "</b>: " + cell(p["points"]) + " points per mesh, " + cell(p["distance"]) +
          ", " + cell(p["chamfer"]) + ", normalization: " + cell(p["normalization"]) + ", F-score tau " +
          cell(p["fscore_tau"]) + ". Predictions <code>" + cell(summary["pred_dir"]) + "</code>, references <code>" +
          cell(summary["ref_dir"]) + "</code>.</p>";
  const json& c = summary["counts"];
  html += "<p>" + cell(c["references"]) + " references, " + cell(c["scored"]) + " scored, " + cell(c["failures"]) +
          " failures, " + cell(c["unmatched_predictions"]) + " predictions without a reference.</p>";
  html += "<table id=\"summary\"><thead><tr><th>metric</th><th>mean</th><th>median</th><th>std</th><th>n</th></tr></thead><tbody>";
  for (const auto& [name, st] : summary["metrics"].items())
    html += "<tr><td>" + html_escape(name) + "</td><td>" + cell(st["mean"]) + "</td><td>" + cell(st["median"]) + "</td><td>" +
            cell(st["std"]) + "</td><td>" + cell(st["count"]) + "</td></tr>";
  html += "</tbody></table><h2>Distributions</h2>";
  for (const auto& [name, st] : summary["metrics"].items()) {
    std::vector<double> values;
    for (const auto& r : rows)
      if (r.contains("metrics") && !r["metrics"][name].is_null()) values.push_back(r["metrics"][name].get<double>());
    if (!values.empty()) html += "<figure>" + reports::svg_histogram(values, 20, name, name) + "</figure>";
  }
  html += "<h2>Samples, worst first</h2><p>Preview images (wireframe, back faces tinted) need <code>edgebench render"
          " --preview</code>, which this build does not have yet.</p>";
  html += "<table id=\"samples\"><thead><tr><th>uid</th><th>status</th><th>reason</th><th>chamfer</th><th>fscore</th>"
          "<th>normal consistency (signed)</th><th>faces</th></tr></thead><tbody>";
  for (const auto& r : rows) {
    const bool ok = r["status"] == "ok";
    html += std::string("<tr class=\"") + (ok ? "ok" : "failed") + "\"><td>" + cell(r["uid"]) + "</td><td>" + cell(r["status"]) +
            "</td><td>" + (r.contains("reason") ? cell(r["reason"]) : "") + "</td><td>" +
            (ok ? cell(r["metrics"]["chamfer"]) : "") + "</td><td>" + (ok ? cell(r["metrics"]["fscore"]) : "") + "</td><td>" +
            (ok ? cell(r["metrics"]["normal_consistency_signed"]) : "") + "</td><td>" +
            (r.contains("quality") ? cell(r["quality"]["faces"]) : "") + "</td></tr>";
  }
  html += "</tbody></table></body></html>\n";
  fs::create_directories(out_dir);
  std::ofstream(fs::path(out_dir) / "index.html") << html;
}

}  // namespace edgebench
