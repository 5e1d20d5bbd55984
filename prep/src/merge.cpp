// `edgebench merge`: part runs of one input and config into one output.
#include <algorithm>
#include <deque>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include <unistd.h>

#include "edgebench/batch/output_lock.h"
#include "edgebench/batch/path_text.h"
#include "edgebench/core/json_number.h"
#include "edgebench/core/text_file.h"
#include "edgebench/prep/pipeline.h"
#include "edgebench/batch/tar_file.h"
#include "duplicates.h"
#include "output_folder.h"
#include "prep_internal.h"

namespace edgebench {
namespace fs = std::filesystem;
using namespace prep;

namespace {

// A part is merged only when verify_prep_output finds nothing wrong with it.
nlohmann::json read_verified_run(const fs::path& part) {
  if (!fs::exists(part / "index.json")) throw MeshError(part.string() + ": not a finished prep run (no index.json)");
  const std::vector<std::string> problems = verify_prep_output(part.string());
  if (!problems.empty())
    throw MeshError(part.string() + ": " + problems.front() + " (" +
                    (problems.size() > 1 ? "and " + std::to_string(problems.size() - 1) + " more problems; " : "") +
                    "`edgebench verify " + part.string() + "` lists every problem); nothing was written");
  return nlohmann::json::parse(read_whole_file((part / "run.json").string()));
}

// The merge is built in a hidden folder beside OUT and renamed onto it: ".NAME.merge-PID.tmp".
// One left by a killed merge (its lock no longer held) is removed by the next merge.
fs::path staging_folder(const fs::path& out) {
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::string prefix = ".";  // built in steps: GCC 12 warns (-Wrestrict) on "." + string
  prefix += out.filename().string();
  prefix += ".merge-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && is_temporary_name(name) &&
        output_lock_holder(e.path().string()).empty())
      fs::remove_all(e.path(), ec);
  }
  return parent / (prefix + std::to_string(::getpid()) + ".tmp");
}

void check_merge_target(const fs::path& out) {
  if (const std::string holder = output_lock_holder(out.string()); !holder.empty())
    throw MeshError(out.string() + ": in use by " + holder + "; wait for that run to end, or use another folder");
  std::error_code ec;
  if (fs::exists(out / "index.json")) throw MeshError(out.string() + ": already holds a prep output");
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw MeshError(out.string() + ": exists and is not an empty folder; merge writes a new folder");
}

// Places a part's shard (journal entry `e`) under its merged name `to`: a hard link when
// possible, else a copy; a rewrite without the members of dropped samples when some were
// dropped. Sets m's bytes and checksum (the part's, or the rewrite's as it was written).
void place_shard(const fs::path& part, const JournalEntry& e, const fs::path& to, const std::set<std::string>& dropped_keys,
                 JournalEntry& m) {
  m.xxh3 = e.xxh3;
  if (dropped_keys.empty()) {
    std::error_code ec;
    fs::create_hard_link(part / e.shard, to, ec);
    if (ec) copy_file_exactly((part / e.shard).string(), to.string());  // another filesystem: copied
  } else {
    ShardWriter w(to.string());
    for (const ShardMember& mem : read_shard((part / e.shard).string()))
      if (!dropped_keys.count(mem.name.substr(0, mem.name.find('.')))) w.add(mem.name, mem.data);
    w.finish();
    m.xxh3 = w.xxh3();
  }
  m.bytes = fs::file_size(to);
}

// A part's failure lines by input index. A dedupe line names the sample that kept its mesh in
// that part, which may itself be a duplicate of an earlier part's mesh (or, parts leaving near
// duplicates to the merge, a near one): it is written anew with the run's first copy
// (`first_copy`, filled in input order), as one full run writes it.
std::vector<std::pair<size_t, std::string>> read_failures(const fs::path& file,
                                                          const std::unordered_map<std::string, DuplicateIndex::Match>& first_copy) {
  std::vector<std::pair<size_t, std::string>> lines;
  std::istringstream in(read_whole_file(file.string()));
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const size_t input = j.at("input").get<size_t>();
    const auto kept = j.contains("content_hash") ? first_copy.find(j["content_hash"].get<std::string>()) : first_copy.end();
    if (j.value("stage", "") == "dedupe" && kept != first_copy.end()) {
      Failure f = duplicate_failure(input, name_field(j, "uid"), name_field(j, "path"), kept->second);
      if (j.contains("metadata")) f.metadata = j["metadata"].dump();
      lines.emplace_back(input, failure_json_line(f));
    } else
      lines.emplace_back(input, line + "\n");
  }
  return lines;
}

PrepSummary merge_into(const std::vector<std::string>& parts, nlohmann::json description, const fs::path& out) {
  // content hash -> the run's first copy: a part's kept mesh itself (an exact match with itself)
  // or the mesh of an earlier part it duplicates
  std::unordered_map<std::string, DuplicateIndex::Match> first_copy;
  std::deque<DuplicateIndex::Kept> themselves;  // what first_copy's matches with themselves point to
  const nlohmann::json config = description.value("config", nlohmann::json::object());
  DuplicateIndex kept(config.value("near_duplicates", true), json_number_or<double>(config, "near_duplicate_bins", 1.5));
  const bool dedupe = config.value("dedupe", true);  // off: a part keeps every copy, so does the merge
  if (dedupe)
    add_dedupe_against(kept, config.value("dedupe_against", std::vector<std::string>()), json_number_or<int>(config, "bins", 512),
                       json_number_or<double>(config, "bound", 0.95));
  std::vector<std::pair<size_t, std::string>> failures;
  std::vector<JournalEntry> merged;
  PrepSummary summary;
  for (size_t i = 0; i < parts.size(); ++i) {
    const fs::path part(parts[i]);
    const auto entries = read_journal((part / "journal.jsonl").string());
    std::set<size_t> dropped_inputs;
    for (const auto& e : entries)
      for (const auto& r : e.records) {
        if (r.variant != 0 || !dedupe) continue;
        const std::optional<DuplicateIndex::Match> m = kept.find(r.content_hash, r.shape, r.geometry);
        if (!m) {
          themselves.push_back({r.uid, r.content_hash, {}, {}});
          first_copy.emplace(r.content_hash, DuplicateIndex::Match{&themselves.back(), true, {}});
          kept.add(r.content_hash, r.shape, r.uid, r.geometry);
          continue;
        }
        first_copy.emplace(r.content_hash, *m);
        dropped_inputs.insert(r.input);
        Failure f = duplicate_failure(r.input, r.uid, r.path, *m);
        f.metadata = r.metadata;
        failures.emplace_back(r.input, failure_json_line(f));
      }
    for (auto& f : read_failures(part / "failures.jsonl", first_copy))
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
      place_shard(part, e, out / m.shard, dropped_keys, m);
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
  tail.failure_bytes = failure_text.size();
  tail.next_input = total;
  merged.push_back(tail);
  std::string journal;
  for (const JournalEntry& e : merged) journal += journal_line(e);
  write_file_atomically((out / "journal.jsonl").string(), journal);
  write_file_atomically((out / "run.json").string(), description.dump(2));
  const nlohmann::json first_index = nlohmann::json::parse(read_whole_file((fs::path(parts[0]) / "index.json").string()));
  write_prep_index(out, description.dump(2), merged, total, status_layout_from_json(first_index.value("status_table", nlohmann::json())));
  summary.inputs = total;
  summary.failures = failures.size();
  summary.shards = merged.size() - 1;
  const FailureCounts counts = count_failures(out, merged, total);
  summary.failed_inputs = counts.failed_inputs;
  summary.failure_reasons = counts.reasons;
  return summary;
}

}  // namespace

PrepSummary merge_prep_outputs(const std::vector<std::string>& parts, const std::string& out_dir) {
  if (parts.empty()) throw MeshError("merge: no part folders given");
  fs::path out = fs::path(out_dir).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();  // "m/" -> "m"
  check_merge_target(out);
  std::vector<nlohmann::json> runs;
  for (const std::string& part : parts) runs.push_back(with_every_config_key(read_verified_run(part)));
  nlohmann::json description = runs[0];
  for (size_t i = 0; i < parts.size(); ++i) {
    nlohmann::json r = runs[i];
    r["part"] = description["part"];
    if (const std::string why = run_difference(description.dump(), r.dump()); !why.empty())
      throw MeshError(parts[i] + ": made from another input or config than " + parts[0] + " (" + why + ")");
    if (runs[i]["part"]["index"] != i || runs[i]["part"]["count"] != parts.size())
      throw MeshError(parts[i] + ": is part " + runs[i]["part"]["index"].dump() + " of " + runs[i]["part"]["count"].dump() +
                      "; give all parts, in order");
  }
  const fs::path staging = staging_folder(out);
  fs::remove_all(staging);
  try {
    OutputLock lock(staging.string(), "merge");
    PrepSummary summary = merge_into(parts, description, staging);
    const std::vector<std::string> problems = verify_output_files(staging);
    if (!problems.empty()) throw MeshError("merge: the merged output fails verification: " + problems.front());
    std::error_code ec;
    fs::rename(staging, out, ec);  // onto a missing or empty folder only: a writer that came meanwhile wins
    if (ec) throw MeshError(out.string() + ": cannot put the merged output in place (" + ec.message() + "); nothing was changed");
    lock.moved_to(out.string());
    return summary;
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace edgebench
