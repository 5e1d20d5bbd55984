// `edgebench merge`: part runs of one input and config into one output.
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "edgebench/prep/pipeline.h"
#include "edgebench/prep/shard.h"
#include "prep_internal.h"

namespace edgebench {
namespace fs = std::filesystem;
using namespace prep;

namespace {

nlohmann::json read_run(const fs::path& part) {
  if (!fs::exists(part / "index.json")) throw MeshError(part.string() + ": not a finished prep run (no index.json)");
  return nlohmann::json::parse(read_whole_file((part / "run.json").string()));
}

// Places a part's shard under its merged name: a hard link when possible, else a copy; a
// rewrite without the members of dropped samples when some were dropped.
uint64_t place_shard(const fs::path& from, const fs::path& to, const std::set<std::string>& dropped_keys) {
  if (dropped_keys.empty()) {
    std::error_code ec;
    fs::create_hard_link(from, to, ec);
    if (ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  } else {
    ShardWriter w(to.string());
    for (const ShardMember& m : read_shard(from.string()))
      if (!dropped_keys.count(m.name.substr(0, m.name.find('.')))) w.add(m.name, m.data);
    w.finish();
  }
  return fs::file_size(to);
}

std::vector<std::pair<size_t, std::string>> read_failures(const fs::path& file) {
  std::vector<std::pair<size_t, std::string>> lines;
  std::istringstream in(read_whole_file(file.string()));
  for (std::string line; std::getline(in, line);)
    lines.emplace_back(nlohmann::json::parse(line).at("input").get<size_t>(), line + "\n");
  return lines;
}

}  // namespace

PrepSummary merge_prep_outputs(const std::vector<std::string>& parts, const std::string& out_dir) {
  if (parts.empty()) throw MeshError("merge: no part folders given");
  const fs::path out(out_dir);
  if (fs::exists(out / "index.json")) throw MeshError(out_dir + ": already holds a prep output");
  fs::create_directories(out);

  nlohmann::json description = read_run(parts[0]);
  auto same_run = [&](nlohmann::json r) {
    r["part"] = description["part"];
    return r == description;
  };
  std::unordered_map<std::string, std::string> first_uid;  // content hash -> uid that kept it
  std::vector<std::pair<size_t, std::string>> failures;
  std::vector<JournalEntry> merged;
  PrepSummary summary;
  for (size_t i = 0; i < parts.size(); ++i) {
    const fs::path part(parts[i]);
    const nlohmann::json run = read_run(part);
    if (!same_run(run)) throw MeshError(parts[i] + ": made from another input or config than " + parts[0]);
    if (run["part"]["index"] != i || run["part"]["count"] != parts.size())
      throw MeshError(parts[i] + ": is part " + run["part"]["index"].dump() + " of " + run["part"]["count"].dump() +
                      "; give all parts, in order");
    const auto entries = read_journal((part / "journal.jsonl").string());
    std::set<size_t> dropped_inputs;
    for (const auto& e : entries)
      for (const auto& r : e.records) {
        if (r.variant != 0) continue;
        const auto [it, first] = first_uid.emplace(r.content_hash, r.uid);
        if (first) continue;
        dropped_inputs.insert(r.input);
        failures.emplace_back(r.input, failure_json_line({r.input, r.uid, r.path, "dedupe", "duplicate of " + it->second}));
      }
    for (auto& f : read_failures(part / "failures.jsonl"))
      if (!dropped_inputs.count(f.first)) failures.push_back(std::move(f));
    for (const auto& e : entries) {
      if (e.shard.empty()) continue;
      JournalEntry m;
      std::set<std::string> dropped_keys;
      for (const auto& r : e.records) {
        if (dropped_inputs.count(r.input)) dropped_keys.insert(r.key);
        else m.records.push_back(r);
      }
      if (m.records.empty()) continue;
      m.shard = shard_name(merged.size());
      m.samples = m.records.size();
      m.bytes = place_shard(part / e.shard, out / m.shard, dropped_keys);
      summary.samples += m.samples;
      merged.push_back(std::move(m));
    }
  }
  std::stable_sort(failures.begin(), failures.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string failure_text;
  for (const auto& f : failures) failure_text += f.second;
  write_file_atomically((out / "failures.jsonl").string(), failure_text);

  const size_t total = description["inputs_total"].get<size_t>();
  description["part"] = {{"index", 0}, {"count", 1}, {"begin", 0}, {"end", total}, {"merged_parts", parts.size()}};
  JournalEntry tail;
  tail.final = true;
  tail.failures = failures.size();
  merged.push_back(tail);
  write_file_atomically((out / "run.json").string(), description.dump(2));
  write_prep_index(out, description.dump(2), merged, total);
  summary.inputs = total;
  summary.failures = failures.size();
  summary.shards = merged.size() - 1;
  return summary;
}

}  // namespace edgebench
