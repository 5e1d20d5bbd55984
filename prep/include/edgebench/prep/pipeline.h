// `edgebench prep`: raw meshes in, WebDataset shards out (SPEC 8), as one TBB parallel_pipeline:
// an ordered reader, parallel processing (load, clean, quantize, filter, augment, tokenize,
// sample; in a helper process per thread unless `isolation` is off), an ordered writer. At most
// 32 x threads inputs are in flight, so memory does not grow with the dataset. Outputs are a pure function of (inputs, config, seed, part): byte-identical
// with any thread count and after a killed run is resumed.
#pragma once
#include <set>
#include <string>

#include "edgebench/load/load_isolated.h"
#include "edgebench/prep/config.h"
#include "edgebench/prep/inputs.h"

namespace edgebench {

struct PrepOptions {
  std::string input;   // folder, manifest, archive or mesh file (list_input_table)
  std::vector<std::string> metadata_tables;  // joined into the inputs' metadata by uid (--metadata)
  std::string out;     // output folder
  PrepConfig config;
  // Config keys the user set (config file, flags). On --resume of a folder an earlier version
  // started, a key that version did not know keeps its earlier behaviour unless given here.
  std::set<std::string> config_given;
  int threads = 0;     // 0 = all cores
  Part part;
  bool resume = false;
  bool force = false;  // a fresh run into a non-empty folder: remove its prep-named files first
  bool quiet = false;
  IsolationOptions isolation;  // processing in helper processes (the CLI turns it on); no effect on outputs
};

struct PrepSummary {
  size_t inputs = 0;     // inputs of this part
  size_t samples = 0;
  size_t failures = 0;   // failure-log lines
  size_t shards = 0;
  size_t resumed_inputs = 0;  // inputs already done by an earlier run (--resume)
  size_t failed_inputs = 0;   // inputs with no sample, not counting those dropped as duplicates
  std::vector<std::pair<std::string, size_t>> failure_reasons;  // "stage: reason" (numbers as N) -> lines, most first
  double seconds = 0;
};

// Writes OUT/shard-NNNNNN.tar, OUT/index.json, OUT/failures.jsonl, OUT/samples.jsonl,
// OUT/journal.jsonl (one line per finished shard, what --resume reads) and the status table
// (OUT/status.csv for a CSV manifest, else OUT/status.jsonl: one row per input, its metadata
// and what became of it). Holds OUT's lock for
// the whole run. A fresh run needs an empty or new OUT (or `force`); --resume needs the same
// input, part and config. Only files prep names and its journal lists are ever removed.
// Throws MeshError for problems with the run itself (another run holds OUT, unwritable
// output, disk full, a config that differs from the one being resumed, stray shards); a bad
// input is never an exception, only a failure-log line.
PrepSummary run_prep(const PrepOptions& options);

// `edgebench merge`: the combined index, sample list and failure log of part runs (given in part
// order) under OUT, with the part shards linked in and renumbered. A sample whose mesh already
// appeared in an earlier part is removed (the shard is rewritten) and logged as a duplicate,
// so the merge holds exactly the samples of one full run. Every part is verified completely
// (verify_prep_output) before anything is written; the output is built in a folder beside OUT
// and renamed into place, so after any failure OUT is as it was. OUT must be new or empty.
PrepSummary merge_prep_outputs(const std::vector<std::string>& parts, const std::string& out);

// `edgebench verify`: every problem of a prep or merge output, one line each (empty: none).
// Checks run.json, index.json, samples.jsonl, journal.jsonl and failures.jsonl against each
// other and against the files: every listed shard exists with its size and XXH3, holds exactly
// its samples' members and every member's bytes parse (npy headers, JSON fields, key, uid,
// PLY); every input is a sample or a failure-log line; no shard-*.tar is unlisted.
std::vector<std::string> verify_prep_output(const std::string& out);

// The loader helper's side of prep with isolation (edgebench-load-worker's HelperTask): one
// input's whole processing, from a task that run_prep encodes. Throws std::runtime_error for a
// malformed task.
std::string run_prep_input_task(const std::string& task);

}  // namespace edgebench
