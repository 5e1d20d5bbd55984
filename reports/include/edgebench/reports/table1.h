// The paper's Table 1 (tokenizer comparison) measured on a corpus, beside the published rows.
#pragma once
#include <string>
#include <vector>

#include "edgebench/metrics/tokenizer_stats.h"

namespace edgebench {

struct Table1Options {
  std::string input;     // what the corpus was made from (shown in the report)
  std::string out_dir;
  std::vector<TokenizerKind> tokenizers = all_tokenizers();
  double timing_seconds = 0.5;
  int threads = 0;       // loading threads (encoding is timed on one)
};

// Measures every tokenizer on the same prepared meshes in one process and writes
// OUT/table1.md, OUT/table1.json and OUT/index.html (self-contained: inline SVG, no scripts,
// no fonts, nothing fetched). Returns the JSON text.
std::string write_table1(const Corpus& corpus, const Table1Options& options);

}  // namespace edgebench
