// Tokenizer statistics of the paper's Table 1 (SPEC 5) over a corpus.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "edgebench/metrics/corpus.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {

struct TokenizerStats {
  TokenizerKind kind{};
  size_t meshes = 0;
  size_t faces_total = 0;
  size_t tokens_total = 0;
  double compression_ratio_mean = 0;   // mean of per-mesh tokens / (9 F)
  double compression_ratio_total = 0;  // total tokens / (9 * total F)
  double subsequences_mean = 0;
  double tokens_per_face_mean = 0;
  double meshes_per_second = 0;        // encode alone, one thread, meshes already prepared
  double faces_per_second = 0;
  double roundtrip_exact_rate = 0;     // decoded triangle set == encoded triangle set
  std::optional<double> orientation_preserved_rate;  // empty for AMT, which discards winding
  std::vector<std::string> roundtrip_failures;        // paths, for diagnosis
  std::vector<double> per_mesh_tokens_per_face;       // distributions, for the report's histograms
  std::vector<double> per_mesh_subsequences;
};

struct StatsOptions {
  double min_timing_seconds = 0.25;  // repeat the timed encode pass until this much time passed
};

TokenizerStats measure_tokenizer(TokenizerKind kind, const Corpus& corpus, const StatsOptions& options = {});

// The JSON object `edgebench stats --json` and `report table1` write per tokenizer.
nlohmann::json tokenizer_stats_json(const TokenizerStats& stats);

// A fixed-width table, one row per tokenizer.
std::string format_stats_table(const std::vector<TokenizerStats>& stats);

}  // namespace edgebench
