// Names and the one entry point over the four tokenizers.
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {

std::string_view tokenizer_name(TokenizerKind kind) {
  switch (kind) {
    case TokenizerKind::EdgeRunner: return "edgerunner";
    case TokenizerKind::Meto: return "meto";
    case TokenizerKind::Amt: return "amt";
    case TokenizerKind::Naive: return "naive";
    case TokenizerKind::EdgeRunnerOpt: return "edgerunner-opt";
  }
  return "?";
}

const std::vector<TokenizerKind>& all_tokenizers() {
  static const std::vector<TokenizerKind> kinds{TokenizerKind::Amt, TokenizerKind::EdgeRunner, TokenizerKind::Meto,
                                                TokenizerKind::Naive, TokenizerKind::EdgeRunnerOpt};
  return kinds;
}

std::optional<TokenizerKind> parse_tokenizer_name(std::string_view name) {
  for (TokenizerKind k : all_tokenizers())
    if (tokenizer_name(k) == name) return k;
  return std::nullopt;
}

QuantizedMesh tokenizer_input(TokenizerKind kind, const PreparedMesh& mesh) {
  return kind == TokenizerKind::Amt ? amt_prepare(mesh.welded) : mesh.quantized;
}

TokenizedMesh tokenize(TokenizerKind kind, const PreparedMesh& mesh) {
  if (mesh.quantized.bins > token::kMaxBins)
    throw MeshError("bins must be at most " + std::to_string(token::kMaxBins) + " (token ids are stored as int16), got " +
                    std::to_string(mesh.quantized.bins));
  TokenizedMesh out;
  switch (kind) {
    case TokenizerKind::EdgeRunner:
    case TokenizerKind::Meto: {
      HalfEdgeEncoder encoder(kind == TokenizerKind::Meto ? TraversalPolicy::meto() : TraversalPolicy::edgerunner());
      out.subsequences = encoder.encode(mesh.quantized, out.tokens);
      out.faces = mesh.quantized.face_count();
      break;
    }
    case TokenizerKind::Amt: {
      const QuantizedMesh amt = amt_prepare(mesh.welded);
      out.subsequences = amt_encode(amt, out.tokens);
      out.faces = amt.face_count();
      break;
    }
    case TokenizerKind::EdgeRunnerOpt:
      out.subsequences = OptimizedEncoder().encode(mesh.quantized, out.tokens);
      out.faces = mesh.quantized.face_count();
      break;
    case TokenizerKind::Naive:
      naive_encode(mesh.quantized, out.tokens);
      out.faces = mesh.quantized.face_count();
      out.subsequences = out.faces;
      break;
  }
  return out;
}

DecodeResult detokenize(TokenizerKind kind, std::span<const int32_t> tokens, int bins) {
  switch (kind) {
    case TokenizerKind::Amt: return amt_decode(tokens);
    case TokenizerKind::Naive: return naive_decode(tokens, bins);
    default: return decode_edgerunner(tokens, bins);
  }
}

}  // namespace edgebench
