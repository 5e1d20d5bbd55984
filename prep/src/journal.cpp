#include "journal.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "edgebench/load/base64.h"
#include "edgebench/batch/path_text.h"

namespace edgebench::prep {
namespace {

// `with_shape`: the journal keeps the shape and geometry for dedupe on resume, merge and
// dedupe_against; samples.jsonl, which users read, does not need them.
nlohmann::json record_json(const SampleRecord& r, bool with_shape) {
  nlohmann::json j = {{"key", r.key}};
  put_name_field(j, "uid", r.uid);
  put_name_field(j, "path", r.path);
  j.update({{"input", r.input}, {"variant", r.variant}, {"content_hash", r.content_hash}, {"faces", r.faces}});
  if (!r.metadata.empty()) j["metadata"] = nlohmann::json::parse(r.metadata);
  if (with_shape && !r.shape.empty()) j["shape"] = r.shape;
  if (with_shape && !r.geometry.empty()) j["geometry"] = base64_encode(r.geometry);
  return j;
}

std::string dump(const nlohmann::json& j) { return j.dump(); }  // names are UTF-8 by put_name_field

}  // namespace

std::string journal_line(const JournalEntry& e) {
  nlohmann::json j = {{"shard", e.shard}, {"samples", e.samples}, {"bytes", e.bytes}, {"xxh3", e.xxh3}, {"next_input", e.next_input},
                      {"failure_bytes", e.failure_bytes}, {"failures", e.failures}, {"final", e.final}};
  j["records"] = nlohmann::json::array();
  for (const auto& r : e.records) j["records"].push_back(record_json(r, true));
  return dump(j) + "\n";
}

nlohmann::json shard_listing(const JournalEntry& e) {
  nlohmann::json j = {{"name", e.shard}, {"samples", e.samples}, {"bytes", e.bytes}};
  if (!e.xxh3.empty()) j["xxh3"] = e.xxh3;
  return j;
}

std::string sample_record_line(const SampleRecord& r, const std::string& shard) {
  nlohmann::json j = record_json(r, false);
  j["shard"] = shard;
  return dump(j) + "\n";
}

std::vector<JournalEntry> read_journal(const std::string& path, uint64_t* valid_bytes) {
  std::vector<JournalEntry> entries;
  std::ifstream in(path, std::ios::binary);
  uint64_t offset = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: a torn last line
    try {
      const auto j = nlohmann::json::parse(line);
      JournalEntry e;
      e.shard = j.at("shard").get<std::string>();
      e.samples = j.at("samples").get<size_t>();
      e.bytes = j.at("bytes").get<uint64_t>();
      e.xxh3 = j.value("xxh3", "");
      e.next_input = j.at("next_input").get<size_t>();
      e.failure_bytes = j.at("failure_bytes").get<uint64_t>();
      e.failures = j.at("failures").get<size_t>();
      e.final = j.at("final").get<bool>();
      for (const auto& r : j.at("records")) {
        std::optional<std::string> geometry = base64_decode(r.value("geometry", ""));
        if (!geometry) throw MeshError("a record's geometry is not base64");
        e.records.push_back({r.at("key"), name_field(r, "uid"), name_field(r, "path"), r.at("input"), r.at("variant"),
                             r.at("content_hash"), r.at("faces"), r.value("shape", std::vector<double>()), std::move(*geometry),
                             r.contains("metadata") ? r["metadata"].dump() : std::string()});
      }
      e.line_bytes = line.size() + 1;
      entries.push_back(std::move(e));
    } catch (const std::exception&) {  // nlohmann's, or MeshError from a malformed name field
      break;
    }
    offset += line.size() + 1;
  }
  if (valid_bytes) *valid_bytes = offset;
  return entries;
}

}  // namespace edgebench::prep
