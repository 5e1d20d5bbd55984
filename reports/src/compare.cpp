// Baseline comparison with per-field rules.
#include "edgebench/reports/compare.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"

namespace edgebench {
using nlohmann::json;

namespace {

struct Rule {
  std::string path;
  bool higher_is_better = false;
  double relative = 0, absolute = 0;
  bool gate = true;  // false: reported, never fails (speed on noisy machines)
};

// Defaults for the suite's own outputs: stats / table1 JSON, and eval summaries.
std::vector<Rule> default_rules(const json& baseline) {
  std::vector<Rule> r;
  if (baseline.contains("tokenizers")) {
    r.push_back({"tokenizers.*.compression_ratio_mean", false, 0.002, 0, true});
    r.push_back({"tokenizers.*.compression_ratio_total", false, 0.002, 0, true});
    r.push_back({"tokenizers.*.subsequences_mean", false, 0.01, 0, true});
    r.push_back({"tokenizers.*.roundtrip_exact_rate", true, 0, 0, true});
    r.push_back({"tokenizers.*.orientation_preserved_rate", true, 0, 0, true});
    r.push_back({"tokenizers.*.meshes_per_second", true, 0.3, 0, false});
  }
  if (baseline.contains("metrics") && baseline.contains("preset")) {
    r.push_back({"metrics.chamfer.mean", false, 0.05, 0, true});
    r.push_back({"metrics.fscore.mean", true, 0.05, 0, true});
    r.push_back({"metrics.normal_consistency_signed.mean", true, 0.05, 0, true});
    r.push_back({"counts.failures", false, 0, 0, true});
  }
  return r;
}

std::vector<Rule> parse_rules(const json& j) {
  std::vector<Rule> rules;
  for (const auto& r : j.at("rules")) {
    Rule rule;
    rule.path = r.at("path").get<std::string>();
    const std::string better = r.at("better").get<std::string>();
    if (better != "higher" && better != "lower") throw std::runtime_error("rule " + rule.path + ": better must be higher or lower");
    rule.higher_is_better = better == "higher";
    rule.relative = r.value("relative", 0.0);
    rule.absolute = r.value("absolute", 0.0);
    rule.gate = r.value("gate", true);
    rules.push_back(rule);
  }
  return rules;
}

// Concrete dotted paths for a pattern with `*` segments, expanded over the baseline's keys.
void expand(const json& node, const std::vector<std::string>& parts, size_t i, const std::string& prefix,
            std::vector<std::string>& out) {
  if (i == parts.size()) return out.push_back(prefix);
  if (!node.is_object()) return out.push_back(prefix.empty() ? parts[i] : prefix + "." + parts[i]);  // reported as missing
  auto join = [&](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  if (parts[i] == "*") {
    for (const auto& [k, v] : node.items()) expand(v, parts, i + 1, join(k), out);
  } else {
    expand(node.contains(parts[i]) ? node[parts[i]] : json(), parts, i + 1, join(parts[i]), out);
  }
}

const json* lookup(const json& root, const std::string& path) {
  const json* node = &root;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
  }
  return node;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

CompareResult bad_input(const std::string& why) {
  CompareResult r;
  r.exit_code = 2;
  r.markdown = "**bad input**: " + why + "\n";
  r.json = json{{"status", "bad input"}, {"reason", why}}.dump(2);
  return r;
}

}  // namespace

CompareResult compare_json_reports(const std::string& baseline_text, const std::string& current_text,
                                   const std::string& rules_text) {
  json base, cur;
  std::vector<Rule> rules;
  try {
    base = json::parse(baseline_text);
    cur = json::parse(current_text);
    rules = rules_text.empty() ? default_rules(base) : parse_rules(json::parse(rules_text));
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }
  if (rules.empty()) return bad_input("no rules given and no default rules for this kind of file");
  CompareResult result;
  json checks = json::array();
  std::string md = "| field | baseline | current | change | rule | status |\n|---|---|---|---|---|---|\n";
  size_t broken = 0;
  for (const Rule& rule : rules) {
    std::vector<std::string> parts, paths;
    std::stringstream ss(rule.path);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    expand(base, parts, 0, "", paths);
    for (const std::string& path : paths) {
      const json *b = lookup(base, path), *c = lookup(cur, path);
      if (!b) return bad_input(path + ": missing from the baseline");
      if (!c) return bad_input(path + ": missing from the current file");
      if (b->is_null() && c->is_null()) continue;  // not applicable (AMT has no orientation)
      if (!b->is_number() || !c->is_number()) return bad_input(path + ": not a number in both files");
      const double bv = b->get<double>(), cv = c->get<double>();
      const double tolerance = std::max(rule.absolute, rule.relative * std::fabs(bv));
      const bool worse = rule.higher_is_better ? cv < bv - tolerance : cv > bv + tolerance;
      const std::string status = !worse ? "ok" : rule.gate ? "REGRESSION" : "worse (not gated)";
      if (worse && rule.gate) ++broken;
      const std::string rule_text = std::string(rule.higher_is_better ? "higher" : "lower") + " is better, tolerance " +
                                    number(tolerance) + (rule.gate ? "" : ", report only");
      md += "| `" + path + "` | " + number(bv) + " | " + number(cv) + " | " + number(cv - bv) + " | " + rule_text +
            " | " + status + " |\n";
      checks.push_back({{"path", path}, {"baseline", bv}, {"current", cv}, {"tolerance", tolerance},
                        {"better", rule.higher_is_better ? "higher" : "lower"}, {"gate", rule.gate}, {"status", status}});
    }
  }
  result.exit_code = broken ? 1 : 0;
  result.markdown = std::string(broken ? "### Regression: " + std::to_string(broken) + " rule(s) broken\n\n" : "### No regression\n\n") + md;
  result.json = json{{"status", broken ? "regression" : "ok"}, {"broken", broken}, {"checks", checks}}.dump(2);
  return result;
}

CompareResult compare_report_files(const std::string& baseline, const std::string& current, const std::string& rules) {
  auto read = [](const std::string& path, std::string& text) {
    try {
      text = read_whole_file(path);
      return true;
    } catch (const MeshError&) {
      return false;
    }
  };
  std::string b, c, r;
  if (!read(baseline, b)) return bad_input(baseline + ": cannot read");
  if (!read(current, c)) return bad_input(current + ": cannot read");
  if (!rules.empty() && !read(rules, r)) return bad_input(rules + ": cannot read");
  return compare_json_reports(b, c, r);
}

}  // namespace edgebench
