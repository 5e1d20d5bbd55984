#include "status_table.h"

#include <fstream>
#include <unordered_map>

#include "edgebench/batch/csv.h"
#include "edgebench/batch/path_text.h"

namespace edgebench::prep {
namespace {

constexpr const char* kOutcomeColumns[] = {"prep_input", "prep_outcome", "prep_samples", "prep_key",
                                           "prep_shard", "prep_stage", "prep_reason"};

struct Row {
  std::string uid, path, metadata;  // metadata: a JSON object's text or ""
  std::string outcome, key, shard, stage, reason;
  size_t samples = 0;
  bool whole_input_failure = false;
};

std::string outcome_of_stage(const std::string& stage) {
  return stage == "filter" ? "filtered" : stage == "dedupe" ? "duplicate" : "failed";
}

std::string csv_text(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.is_null() ? "" : v.dump(); }

}  // namespace

nlohmann::json status_layout_json(const StatusLayout& layout) {
  return {{"name", layout.file_name()}, {"format", layout.csv ? "csv" : "jsonl"}, {"columns", layout.columns}};
}

StatusLayout status_layout_from_json(const nlohmann::json& j) {
  StatusLayout layout;
  if (!j.is_object()) return layout;
  layout.csv = j.value("format", "") == "csv";
  layout.columns = j.value("columns", std::vector<std::string>());
  return layout;
}

std::string status_table(const StatusLayout& layout, const std::vector<JournalEntry>& entries,
                         const std::filesystem::path& failures, size_t begin, size_t end) {
  std::unordered_map<size_t, Row> rows;
  for (const JournalEntry& e : entries)
    for (const SampleRecord& r : e.records) {
      Row& row = rows[r.input];
      if (row.samples == 0 || r.variant == 0) {
        row.uid = r.uid, row.path = r.path, row.metadata = r.metadata, row.key = r.key, row.shard = e.shard;
        row.outcome = "sample";
      }
      ++row.samples;
    }
  std::ifstream in(failures, std::ios::binary);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("input")) continue;  // verify reports it
    Row& row = rows[j["input"].get<size_t>()];
    if (row.samples > 0 || row.whole_input_failure) continue;
    const bool whole = !j.contains("variant");
    if (!row.outcome.empty() && !whole) continue;  // a variant's line is kept only until a whole-input one
    row.uid = name_field(j, "uid"), row.path = name_field(j, "path");
    row.metadata = j.contains("metadata") ? j["metadata"].dump() : "";
    row.stage = j.value("stage", ""), row.reason = j.value("reason", "");
    row.outcome = outcome_of_stage(row.stage);
    row.whole_input_failure = whole;
  }
  std::string out;
  if (layout.csv) {
    std::vector<std::string> header = {"uid", "path"};
    header.insert(header.end(), layout.columns.begin(), layout.columns.end());
    header.insert(header.end(), std::begin(kOutcomeColumns), std::end(kOutcomeColumns));
    out += csv_line(header);
  }
  for (size_t i = begin; i < end; ++i) {
    const auto it = rows.find(i);
    if (it == rows.end()) continue;  // neither sample nor failure: verify reports it
    const Row& row = it->second;
    const nlohmann::json metadata = row.metadata.empty() ? nlohmann::json::object() : nlohmann::json::parse(row.metadata);
    const std::vector<std::string> outcome = {std::to_string(i), row.outcome, std::to_string(row.samples), row.key,
                                              row.shard, row.stage, row.reason};
    if (layout.csv) {
      std::vector<std::string> fields = {row.uid, row.path};
      for (const std::string& c : layout.columns) fields.push_back(metadata.contains(c) ? csv_text(metadata[c]) : "");
      fields.insert(fields.end(), outcome.begin(), outcome.end());
      out += csv_line(fields);
      continue;
    }
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    nlohmann::json names;
    put_name_field(names, "uid", row.uid);
    put_name_field(names, "path", row.path);
    for (const char* k : {"uid", "uid_hex", "path", "path_hex"})
      if (names.contains(k)) j[k] = names[k];
    for (const std::string& c : layout.columns)
      if (metadata.contains(c)) j[c] = metadata[c];
    j["prep_input"] = i, j["prep_outcome"] = row.outcome, j["prep_samples"] = row.samples;
    for (size_t k = 3; k < outcome.size(); ++k) j[kOutcomeColumns[k]] = outcome[k];
    out += j.dump() + "\n";
  }
  return out;
}

}  // namespace edgebench::prep
