#include "output_folder.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "edgebench/batch/failure_reasons.h"
#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"
#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/prep/config.h"

namespace edgebench::prep {
namespace fs = std::filesystem;

bool is_temporary_name(const std::string& name) { return name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0; }

bool is_prep_file_name(const std::string& name) {
  std::string base = name;
  if (is_temporary_name(base)) base.resize(base.size() - 4);
  static const std::set<std::string> fixed = {"run.json",      "index.json",   "samples.jsonl", "failures.jsonl",
                                                  "journal.jsonl", "status.jsonl", "status.csv"};
  if (fixed.count(base)) return true;
  if (base.size() != 16 || base.rfind("shard-", 0) != 0 || base.compare(12, 4, ".tar") != 0) return false;
  return std::all_of(base.begin() + 6, base.begin() + 12, [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

void claim_fresh_folder(const fs::path& out, bool force) {
  std::vector<std::string> names;
  bool only_temporaries = true;  // what a prep run killed before its run.json leaves
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name == OutputLock::kFileName) continue;
    names.push_back(name);
    only_temporaries &= is_prep_file_name(name) && is_temporary_name(name);
  }
  if (names.empty()) return;
  if (only_temporaries) {
    for (const std::string& name : names) fs::remove(out / name);
    return;
  }
  std::sort(names.begin(), names.end());
  if (!force) {
    std::string listed;
    for (size_t i = 0; i < names.size() && i < 5; ++i) listed += (i ? ", " : "") + printable_name(names[i]);
    if (names.size() > 5) listed += ", ... (" + std::to_string(names.size()) + " entries)";
    throw MeshError(out.string() + ": not empty and not a prep run (" + listed +
                    "); give an empty or new folder, or --force to remove only the prep-named files in it");
  }
  for (const std::string& name : names) {
    if (!is_prep_file_name(name) || !fs::is_regular_file(fs::symlink_status(out / name))) continue;
    std::fprintf(stderr, "prep: --force: removing %s\n", printable_name((out / name).string()).c_str());
    fs::remove(out / name);
  }
}

namespace {

bool same_input(const nlohmann::json& a, const nlohmann::json& b) {
  if (a == b) return true;
  if (!a.is_string() || !b.is_string()) return false;
  std::error_code ec;
  return fs::equivalent(a.get<std::string>(), b.get<std::string>(), ec) && !ec;
}

std::string difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& at) {
  if (at == "input") return same_input(a, b) ? "" : at + ": " + a.dump() + " in the folder, " + b.dump() + " now";
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const std::string& k : keys) {
      const std::string where = at.empty() ? k : at + "." + k;
      if (!a.contains(k) || !b.contains(k))
        return where + ": " + (a.contains(k) ? a[k].dump() : "absent") + " in the folder, " +
               (b.contains(k) ? b[k].dump() : "absent") + " now";
      if (std::string d = difference(a[k], b[k], where); !d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : at + ": " + a.dump() + " in the folder, " + b.dump() + " now";
}

// What a run without the key did, for config keys added since edgebench 0.1 whose default
// changed that: a folder an earlier version started resumes as it began. The other added keys
// (follow_symlinks, self_intersection_budget, max_self_intersections) keep the earlier
// behaviour at their defaults.
const nlohmann::json& behaviour_before_key() {
  static const nlohmann::json before = {{"orient", "keep"}, {"near_duplicates", false}};
  return before;
}

}  // namespace

nlohmann::json with_every_config_key(nlohmann::json run) {
  if (!run.is_object() || !run.contains("config") || !run["config"].is_object()) return run;
  nlohmann::json& config = run["config"];
  for (const auto& [key, value] : behaviour_before_key().items())
    if (!config.contains(key)) config[key] = value;
  const nlohmann::json defaults = nlohmann::json::parse(prep_config_json(PrepConfig{}));  // a named object: items() refers to it
  for (const auto& [key, value] : defaults.items())
    if (!config.contains(key)) config[key] = value;
  return run;
}

std::string run_difference(const std::string& before, const std::string& now) {
  try {
    return difference(nlohmann::json::parse(before), nlohmann::json::parse(now), "");
  } catch (const nlohmann::json::exception& e) {
    return std::string("run.json does not parse: ") + e.what();
  }
}

FailureCounts count_failures(const fs::path& out, const std::vector<JournalEntry>& entries, size_t inputs) {
  std::set<size_t> with_samples;
  for (const auto& e : entries)
    for (const auto& r : e.records) with_samples.insert(r.input);
  FailureCounts c;
  c.failed_inputs = inputs - std::min(inputs, with_samples.size());
  std::error_code ec;
  c.reasons = count_failure_reasons(fs::exists(out / "failures.jsonl", ec) ? read_whole_file((out / "failures.jsonl").string()) : "");
  for (const auto& [reason, count] : c.reasons)  // a duplicate is dropped on purpose, not failed
    if (reason.rfind("dedupe: ", 0) == 0) c.failed_inputs -= std::min(c.failed_inputs, count);
  return c;
}

}  // namespace edgebench::prep
