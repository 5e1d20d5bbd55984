#include "edgebench/tokenizer/token_file.h"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "edgebench/core/json_number.h"
#include "edgebench/core/npy.h"

namespace edgebench {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Tokens narrow(const std::vector<int64_t>& values, const std::string& path) {
  Tokens out(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i] < std::numeric_limits<int32_t>::min() || values[i] > std::numeric_limits<int32_t>::max())
      throw MeshError(path + ": token " + std::to_string(values[i]) + " at index " + std::to_string(i) +
                      " does not fit a token id");
    out[i] = int32_t(values[i]);
  }
  return out;
}

}  // namespace

std::string no_raw_ids_message(TokenizerKind kind) {
  std::string with;
  for (const TokenizerInfo& t : tokenizer_table())
    if (t.raw_ids != "none") with += (with.empty() ? "" : ", ") + std::string(t.name);
  return "tokenizer '" + std::string(tokenizer_name(kind)) + "' has no public code's numbering (raw ids exist for " + with + ")";
}

Tokens to_raw_ids(TokenizerKind kind, const Tokens& ids) {
  if (tokenizer_info(kind).raw_ids == "none") throw MeshError(no_raw_ids_message(kind));
  if (kind == TokenizerKind::Amt) return amt_to_raw(ids);
  const int32_t offset = patch_code_of(kind) ? token::kCoord0 : token::kMetoRawOffset;  // BPT, DeepMesh: codes + 6
  Tokens raw;
  raw.reserve(ids.size());
  for (int32_t t : ids)
    if (t >= token::kN) raw.push_back(t - offset);  // BOS, EOS, PAD have no raw form
  return raw;
}

Tokens from_raw_ids(TokenizerKind kind, const Tokens& raw) {
  if (tokenizer_info(kind).raw_ids == "none") throw MeshError(no_raw_ids_message(kind));
  Tokens ids(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (kind == TokenizerKind::Amt) ids[i] = raw[i] == kAmtBins ? token::kB : raw[i] + token::kCoord0;
    else ids[i] = raw[i] + (patch_code_of(kind) ? token::kCoord0 : token::kMetoRawOffset);
  }
  return ids;
}

TokenFile read_token_file(const std::string& path, std::optional<TokenizerKind> kind, bool raw) {
  TokenFile file;
  if (ends_with(path, ".npy")) {
    file.tokens = narrow(read_npy_integers(path), path);
  } else {
    std::ifstream in(path);
    if (!in) throw MeshError(path + ": cannot open");
    nlohmann::json j;
    try {
      in >> j;
      const auto& tokens = j.is_array() ? j : j.at("tokens");
      if (!tokens.is_array()) throw MeshError(path + ": \"tokens\" must be an array");
      std::vector<int64_t> values;
      values.reserve(tokens.size());
      for (size_t i = 0; i < tokens.size(); ++i) values.push_back(json_number<int64_t>(tokens[i], path + ": token " + std::to_string(i)));
      file.tokens = narrow(values, path);
      if (j.is_object() && j.contains("tokenizer")) {
        auto k = parse_tokenizer_name(j["tokenizer"].get<std::string>());
        if (!k) throw MeshError(path + ": " + unknown_tokenizer_message(j["tokenizer"].get<std::string>()));
        file.tokenizer = *k;
      }
      if (j.is_object() && j.contains("bins")) file.bins = json_number<int>(j["bins"], path + ": bins");
    } catch (const nlohmann::json::exception& e) {
      throw MeshError(path + ": not a token file: " + e.what());
    }
  }
  if (kind) file.tokenizer = *kind;
  file.bins = tokenizer_bins(file.tokenizer, file.bins);
  if (file.bins < 2 || file.bins > 65536) throw MeshError(path + ": bins must lie in 2..65536");
  if (raw) file.tokens = from_raw_ids(file.tokenizer, file.tokens);
  return file;
}

void write_token_file(const std::string& path, const TokenFile& file, bool raw) {
  const Tokens tokens = raw ? to_raw_ids(file.tokenizer, file.tokens) : file.tokens;
  std::string bytes;
  if (ends_with(path, ".npy")) {
    std::vector<int16_t> narrow(tokens.begin(), tokens.end());
    bytes = npy_bytes_int16(narrow);
  } else if (ends_with(path, ".json")) {
    nlohmann::json j;
    j["tokenizer"] = std::string(tokenizer_name(file.tokenizer));
    j["bins"] = file.bins;
    j["ids"] = raw ? "raw" : "model";
    j["tokens"] = tokens;
    if (!file.stats_json.empty()) j["stats"] = nlohmann::json::parse(file.stats_json);
    bytes = j.dump() + "\n";
  } else {
    throw MeshError(path + ": unknown token file format (use .json or .npy)");
  }
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out.flush()) throw MeshError(path + ": write failed");
}

}  // namespace edgebench
