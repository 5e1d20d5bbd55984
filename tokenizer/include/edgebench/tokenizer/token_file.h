// Token sequence files: `.json` ({"tokenizer", "bins", "tokens", "stats"}) or `.npy` (int16).
// Files always hold model ids; `raw` converts from/to the public codes' own numbering
// (meto: model id - 3; AMT: coordinates 0..127, separator 128).
#pragma once
#include <optional>
#include <string>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {

struct TokenFile {
  TokenizerKind tokenizer = TokenizerKind::EdgeRunner;
  int bins = token::kDefaultBins;
  Tokens tokens;          // model ids
  std::string stats_json; // optional per-mesh statistics, a JSON object
};

// Throws MeshError naming the file for an unreadable file or a value outside int32.
// `kind` overrides the file's tokenizer (and is the only source for .npy).
TokenFile read_token_file(const std::string& path, std::optional<TokenizerKind> kind, bool raw = false);
void write_token_file(const std::string& path, const TokenFile& file, bool raw = false);

// Both throw MeshError (no_raw_ids_message) for a tokenizer whose table row says raw ids "none"
// (naive, edgerunner-compact: no public code to number like).
Tokens to_raw_ids(TokenizerKind kind, const Tokens& model_ids);
Tokens from_raw_ids(TokenizerKind kind, const Tokens& raw_ids);
std::string no_raw_ids_message(TokenizerKind kind);

}  // namespace edgebench
