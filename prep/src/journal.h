// The run's journal (OUT/journal.jsonl): one line per finished shard, written after the shard's
// rename. It is what --resume trusts, and where index.json and samples.jsonl come from.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace edgebench::prep {

struct SampleRecord {
  std::string key, uid, path;
  size_t input = 0;
  int variant = 0;
  std::string content_hash;  // of the input's original mesh (what dedupe compares)
  size_t faces = 0;
  std::vector<double> shape;  // variant 0: the original's shape_signature (empty in journals before 0.4)
  std::string geometry;       // variant 0, near duplicates on: encode_quantized_mesh of the original
                              // (base64 in the journal; empty in journals before 0.5)
  std::string metadata;       // the input's metadata (a JSON object's text), "" when it has none
};

struct JournalEntry {
  std::string shard;          // empty for the final entry of a run that ends without a partial shard
  size_t samples = 0;
  uint64_t bytes = 0;         // shard file size
  std::string xxh3;           // XXH3-64 of the shard file, 16 hex digits (empty in journals before 0.2)
  size_t next_input = 0;      // every input before this one is finished
  uint64_t failure_bytes = 0; // size of failures.jsonl at that point
  size_t failures = 0;        // lines of failures.jsonl at that point
  bool final = false;         // the run ended here
  std::vector<SampleRecord> records;
  uint64_t line_bytes = 0;    // read_journal: the length of its line in the file (not written)
};

std::string journal_line(const JournalEntry& e);
// A shard's entry in index.json: name, samples, bytes, and xxh3 (absent in outputs of
// edgebench 0.1, whose journals have none: those still verify and merge, unchecksummed).
nlohmann::json shard_listing(const JournalEntry& e);
// Entries of a journal file, stopping at the first line that does not parse (a torn write).
std::vector<JournalEntry> read_journal(const std::string& path, uint64_t* valid_bytes = nullptr);
std::string sample_record_line(const SampleRecord& r, const std::string& shard);

}  // namespace edgebench::prep
