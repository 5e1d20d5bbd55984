// The status table (OUT/status.csv or OUT/status.jsonl): one row per input of the run, in input
// order: uid, path, the input's metadata columns, then what became of it (prep_input,
// prep_outcome = sample | filtered | duplicate | failed, prep_samples, prep_key, prep_shard,
// prep_stage, prep_reason). CSV when the input was a CSV manifest, else JSON Lines, so it joins
// back to the user's table by uid. A function of samples and failure lines only: prep, merge
// and verify compute the same text.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "journal.h"

namespace edgebench::prep {

struct StatusLayout {
  bool csv = false;
  std::vector<std::string> columns;  // metadata columns, in the manifest's order
  std::string file_name() const { return csv ? "status.csv" : "status.jsonl"; }
};

nlohmann::json status_layout_json(const StatusLayout& layout);  // index.json's "status_table"
StatusLayout status_layout_from_json(const nlohmann::json& j);  // null -> JSON Lines, no columns

// The table of inputs [begin, end) from the journal's records and failures.jsonl at `failures`
// (every input is one or the other: verify checks it). Cost: one pass over each.
std::string status_table(const StatusLayout& layout, const std::vector<JournalEntry>& entries,
                         const std::filesystem::path& failures, size_t begin, size_t end);

}  // namespace edgebench::prep
