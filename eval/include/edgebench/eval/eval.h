// `edgebench eval`: scores a folder of model outputs against reference meshes with a named
// metric preset, and says exactly what it did.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "edgebench/load/load_isolated.h"

namespace edgebench {

struct EvalOptions {
  std::string pred_dir, ref_dir, out_dir;
  std::string preset = "mav2";
  std::string match = "uid";      // uid: file name up to its first dot; name: file name without its last extension
  std::string tokenizer = "edgerunner";  // for token predictions (.npy, .json) without a tokenizer field
  uint64_t seed = 0;
  // A custom preset: the named one with these changes (reported under "<name>-custom").
  std::optional<size_t> points;
  std::optional<double> fscore_tau;
  std::optional<bool> squared;
  std::string align = "none";  // none: the preset's published rule; bbox: the prediction's box onto the reference's first
  bool partial = false;        // score unfinished token predictions (no EOS, or cut inside a face) on their valid prefix
  const MeshLoader* loader = nullptr;  // null: load in this process; the CLI passes helper processes
  bool follow_symlinks = false;        // read symlinks in --pred / --ref that lead out of them (refused by default)
  size_t max_faces = 2'000'000;        // a prediction or reference with more faces is a failed row (a small file can stand for millions)
};

struct EvalSummary {
  size_t references = 0, predictions = 0, scored = 0, failures = 0, truncated = 0, warnings = 0;
  std::string table;  // a short readable table of the means
};

// The metrics of a scored sample, in the order every output lists them (docs/METRICS.md).
const std::vector<std::string>& eval_metric_names();

// Writes OUT/per_sample.jsonl, OUT/per_sample.csv and OUT/summary.json. Every reference gets a
// line: scored, or a failure with its reason (missing, unreadable, undecodable, unfinished,
// empty, no area); a prediction without a reference is listed too. Token predictions are decoded
// in their tokenizer's frame and mapped into the reference's frame (TokenizerInfo::frame_bound). Throws MeshError for an unknown preset or
// unreadable folders. Deterministic for a given seed.
EvalSummary run_eval(const EvalOptions& options);

}  // namespace edgebench
