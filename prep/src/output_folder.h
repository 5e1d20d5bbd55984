// What prep and merge may do to an output folder: only ever remove or overwrite files that
// prep's own naming and journal say a prep run wrote (docs/PREP.md, "What prep guarantees").
#pragma once
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "journal.h"

namespace edgebench::prep {

// shard-NNNNNN.tar, run.json, index.json, samples.jsonl, failures.jsonl, journal.jsonl, and
// each of these with ".tmp" (an unfinished write).
bool is_prep_file_name(const std::string& name);
bool is_temporary_name(const std::string& name);  // ends in ".tmp"

// A fresh run's folder must be empty but for the lock. Otherwise throws MeshError listing what
// is there; with `force`, removes the prep-named files (printing each on stderr) and leaves
// every other file alone.
void claim_fresh_folder(const std::filesystem::path& out, bool force);

// Why run.json's text `before` cannot be resumed with `now`: "FIELD: A in the folder, B now"
// for the first differing field, or an empty string when they describe the same run. The
// input path matches when both name the same file or folder (in, in/, ./in, /abs/in).
std::string run_difference(const std::string& before, const std::string& now);

// run.json (parsed) with every config key: those the version that wrote it did not know, as
// that version behaved (an earlier default where today's changed the behaviour, today's default
// otherwise). Anything but an object with a "config" object comes back as it is.
nlohmann::json with_every_config_key(nlohmann::json run);

// Failures of a finished prep or merge output, for the summary and the exit code.
struct FailureCounts {
  size_t failed_inputs = 0;  // inputs with no sample that were not dropped as duplicates
  std::vector<std::pair<std::string, size_t>> reasons;  // "stage: reason" (numbers as N), most frequent first
};
FailureCounts count_failures(const std::filesystem::path& out, const std::vector<JournalEntry>& entries, size_t inputs);

}  // namespace edgebench::prep
