// `edgebench prep`: raw meshes in, WebDataset shards out (SPEC 8), as one TBB parallel_pipeline:
// an ordered reader, parallel processing (load, clean, quantize, filter, augment, tokenize,
// sample; in a helper process per thread unless `isolation` is off), an ordered writer. At most
// 32 x threads inputs are in flight, so memory does not grow with the dataset. Outputs are a pure function of (inputs, config, seed, part): byte-identical
// with any thread count and after a killed run is resumed.
#pragma once
#include <string>

#include "edgebench/core/load_isolated.h"
#include "edgebench/prep/config.h"
#include "edgebench/prep/inputs.h"

namespace edgebench {

struct PrepOptions {
  std::string input;   // folder or manifest
  std::string out;     // output folder
  PrepConfig config;
  int threads = 0;     // 0 = all cores
  Part part;
  bool resume = false;
  bool quiet = false;
  IsolationOptions isolation;  // processing in helper processes (the CLI turns it on); no effect on outputs
};

struct PrepSummary {
  size_t inputs = 0;     // inputs of this part
  size_t samples = 0;
  size_t failures = 0;   // failure-log lines
  size_t shards = 0;
  size_t resumed_inputs = 0;  // inputs already done by an earlier run (--resume)
  double seconds = 0;
};

// Writes OUT/shard-NNNNNN.tar, OUT/index.json, OUT/failures.jsonl, OUT/samples.jsonl and
// OUT/journal.jsonl (one line per finished shard, what --resume reads). Throws MeshError for
// problems with the run itself (unwritable output, disk full, a config that differs from
// the one being resumed); a bad input is never an exception, only a failure-log line.
PrepSummary run_prep(const PrepOptions& options);

// `edgebench merge`: the combined index, sample list and failure log of part runs (given in part
// order) under OUT, with the part shards moved in and renumbered. A sample whose mesh already
// appeared in an earlier part is removed (the shard is rewritten) and logged as a duplicate,
// so the merge holds exactly the samples of one full run.
PrepSummary merge_prep_outputs(const std::vector<std::string>& parts, const std::string& out);

// The loader helper's side of prep with isolation (edgebench-load-worker's HelperTask): one
// input's whole processing, from a task that run_prep encodes. Throws std::runtime_error for a
// malformed task.
std::string run_prep_input_task(const std::string& task);

}  // namespace edgebench
