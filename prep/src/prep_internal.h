// Pieces of the prep pipeline shared by pipeline.cpp and merge.cpp.
#pragma once
#include "edgebench/load/load_isolated.h"
#include "edgebench/core/text_file.h"
#include <string>
#include <vector>

#include "edgebench/prep/config.h"
#include "edgebench/prep/inputs.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "duplicates.h"
#include "journal.h"
#include "status_table.h"
#include <filesystem>

namespace edgebench::prep {

struct Failure {
  size_t input = 0;  // global input index: failure logs are in input order
  std::string uid, path, stage, reason;
  int variant = -1;  // -1: the whole input
  std::string content_hash;  // dedupe lines: the kept mesh's hash, so a merge can name the run's first copy
  std::string duplicate;     // dedupe lines: "exact" or "near"
  double hausdorff_bins = 0; // near: the distance to the kept mesh is at most this
  std::string metadata;      // the input's metadata (JSON object text), set by the writer; "" for none
};

struct Sample {
  int variant = 0;
  std::string key;
  size_t faces = 0;
  std::vector<std::pair<std::string, std::string>> members;  // tar member name, bytes
};

// Everything the ordered writer needs about one input, computed in parallel.
struct ProcessedInput {
  size_t index = 0;
  InputItem item;
  bool accepted = false;    // the original passed every stage (variants may still fail)
  uint64_t content_hash = 0;
  std::vector<double> shape;  // shape_signature of the original, for near-duplicate dedupe
  std::string geometry;       // encode_quantized_mesh of the original (near duplicates on), to measure them
  std::vector<Sample> samples;
  std::vector<Failure> failures;
};

// An input that failed as a whole at `stage` (no samples, one failure line).
ProcessedInput failed_input(size_t index, const InputItem& item, const std::string& stage, const std::string& reason);

// A pure function of its arguments: load, clean, quantize, filter, augment, tokenize, sample.
ProcessedInput process_input(size_t index, const InputItem& item, const PrepConfig& config, const MeshLoader& loader);

// process_input run in one of `helpers` (isolated), given the config as prep_config_json; the
// same result, or a "load" failure when the helper crashes or runs over its budgets.
ProcessedInput process_input_in_helper(size_t index, const InputItem& item, const std::string& config_json,
                                       const MeshLoader& helpers);

std::string failure_json_line(const Failure& f);  // one JSON object and '\n'
// The dedupe line of an input that `m` names (its kind and distance carried along).
Failure duplicate_failure(size_t input, const std::string& uid, const std::string& path, const DuplicateIndex::Match& m);
std::string shard_name(size_t n);  // shard-NNNNNN.tar
// index.json and samples.jsonl from the journal entries; `description` is run.json's text.
// The status table too (status_table.h), laid out as `status`.
void write_prep_index(const std::filesystem::path& out, const std::string& description,
                      const std::vector<JournalEntry>& entries, size_t inputs, const StatusLayout& status);

// verify_prep_output without the lock check (merge verifies its own output while holding it).
std::vector<std::string> verify_output_files(const std::filesystem::path& out);

}  // namespace edgebench::prep
