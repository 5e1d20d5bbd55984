// The tokenizer table (what each tokenizer is, said once) and the one entry point over all of them.
#include "edgebench/tokenizer/tokenizer.h"

#include "edgebench/core/similarity.h"

#include <array>

namespace edgebench {
namespace {

constexpr std::array<TokenizerInfo, 8> kTable{{
    {TokenizerKind::Amt, "amt", kAmtBins, false, "MeshAnythingV2's adjacent mesh tokenization (AMT)",
     "own preparation (normalize by the longest side, 128 bins, faces sorted), then strips of adjacent faces; O(F log F)",
     "strips; separator B", "coordinates 0..127, separator 128", 1.0},
    {TokenizerKind::EdgeRunner, "edgerunner", 0, true, "the EdgeRunner paper's half-edge traversal",
     "EdgeBreaker-style walk; twins only across opposite half-edges, so no face is flipped; O(V + F log F)",
     "EdgeRunner detokenizer (B, N, P)", "meto numbering: id - 3 (L = 0, R = 1, BOM = 2)", 0.95},
    {TokenizerKind::Meto, "meto", 0, false, "bit-exact with the public EdgeRunner release (meto, Engine_LR_ABSCO)",
     "the release's walk: first two faces on an edge are twins (flipped if needed), shorter loop first at S; O(V + F log F) plus meto's loop walks",
     "EdgeRunner detokenizer (B, N, P)", "meto numbering: id - 3 (L = 0, R = 1, BOM = 2)", 0.95},
    {TokenizerKind::Naive, "naive", 0, true, "9 coordinates per face, PolyGen ordering",
     "vertices sorted by z, y, x; faces rotated to their lowest index and sorted; O(F log F)",
     "9 coordinates per face", "none", 0.95},
    {TokenizerKind::EdgeRunnerOpt, "edgerunner-opt", 0, false,
     "EdgeRunner's vocabulary and decoder, the walk with the fewest sub-sequences per mesh",
     "the fewer of greedy strips and the edgerunner walk (both keep the winding); where that exceeds meto, the fewer of meto's walk and strips that may flip faces; three or four encoders' cost",
     "EdgeRunner detokenizer (B, N, P)", "meto numbering: id - 3 (L = 0, R = 1, BOM = 2)", 0.95},
    {TokenizerKind::Bpt, "bpt", 128, false, "token-identical with BPT's public serialization (whaohan/bpt)",
     "own preparation (axes z, x, y; 0.95 of [-1, 1]; 128 bins; block-first vertex order), then patches around the highest-degree corner, each vertex a block (8^3) and offset (16^3) code, repeated blocks left out; O(V + F log F)",
     "fans around each patch's centre", "BPT's codes: id - 6 (blocks 0..511, offsets 512..4607, patch-start blocks 4608..5119)", 0.95},
    {TokenizerKind::DeepMesh, "deepmesh", 512, false, "token-identical with DeepMesh's public serialization (zhaorw02/DeepMesh)",
     "BPT's preparation and patches at 512 bins, each vertex a patch (4^3), block (8^3) and offset (16^3) code, repeated leading levels left out; O(V + F log F)",
     "fans around each patch's centre", "DeepMesh's codes: id - 6 (patches 0..63, blocks 64..575, offsets 576..4671, patch starts 4672..4735)", 0.95},
    {TokenizerKind::EdgeRunnerCompact, "edgerunner-compact", 128, true,
     "EdgeRunner's walk with BPT-style coordinates: about 1.3 tokens a face at 128 bins",
     "the edgerunner walk at 128 bins (SPEC 1 quantization); each vertex one token (N/P fused with its parallelogram residual within 8 bins) where it can, else its offset in the current 16^3 block, else block and offset; O(V + F log F)",
     "EdgeRunner's faces from the compact grammar's state", "none", 0.95},
}};

}  // namespace

std::span<const TokenizerInfo> tokenizer_table() { return kTable; }

const TokenizerInfo& tokenizer_info(TokenizerKind kind) {
  for (const TokenizerInfo& t : kTable)
    if (t.kind == kind) return t;
  return kTable[0];  // unreachable: every kind has a row (tested)
}

std::string_view tokenizer_name(TokenizerKind kind) { return tokenizer_info(kind).name; }

const std::vector<TokenizerKind>& all_tokenizers() {
  static const std::vector<TokenizerKind> kinds = [] {
    std::vector<TokenizerKind> k;
    for (const TokenizerInfo& t : kTable) k.push_back(t.kind);
    return k;
  }();
  return kinds;
}

std::optional<TokenizerKind> parse_tokenizer_name(std::string_view name) {
  for (const TokenizerInfo& t : kTable)
    if (t.name == name) return t.kind;
  return std::nullopt;
}

std::string tokenizer_names(std::string_view separator) {
  std::string out;
  for (const TokenizerInfo& t : kTable) out += (out.empty() ? "" : std::string(separator)) + std::string(t.name);
  return out;
}

std::string unknown_tokenizer_message(std::string_view name) {
  return "unknown tokenizer '" + std::string(name) + "' (" + tokenizer_names() + ")";
}

int tokenizer_bins(TokenizerKind kind, int bins) {
  const int fixed = tokenizer_info(kind).fixed_bins;
  return fixed ? fixed : bins;
}

const PatchCode* patch_code_of(TokenizerKind kind) {
  if (kind == TokenizerKind::Bpt) return &bpt_code();
  if (kind == TokenizerKind::DeepMesh) return &deepmesh_code();
  return nullptr;
}

bool prepares_own_input(TokenizerKind kind) { return kind == TokenizerKind::Amt || patch_code_of(kind); }

QuantizedMesh own_input(TokenizerKind kind, std::span<const double> positions, std::span<const uint32_t> faces) {
  if (const PatchCode* code = patch_code_of(kind)) return patch_prepare(positions, faces, code->bins);
  return amt_prepare(positions, faces);
}

namespace {
// Whether a tokenizer encodes SPEC 1's quantized mesh as prepared: no own preparation, and its
// bins (if fixed) are the mesh's.
bool encodes_as_prepared(TokenizerKind kind, const PreparedMesh& mesh) {
  const int bins = tokenizer_info(kind).fixed_bins;
  return !prepares_own_input(kind) && (bins == 0 || bins == mesh.quantized.bins);
}
}  // namespace

QuantizedMesh tokenizer_input(TokenizerKind kind, const PreparedMesh& mesh) {
  if (encodes_as_prepared(kind, mesh)) return mesh.quantized;
  if (prepares_own_input(kind)) {  // in float64, as the public Python code computes
    const std::vector<double> positions(mesh.welded.positions.begin(), mesh.welded.positions.end());
    return own_input(kind, positions, mesh.welded.faces);
  }
  Mesh normalized = mesh.welded;  // the same normalization, quantized to the tokenizer's bins
  apply_map(mesh.normalization, normalized.positions, 3);
  return quantize_mesh(normalized, tokenizer_info(kind).fixed_bins);
}

MeshEncoder::MeshEncoder(TokenizerKind kind)
    : kind_(kind), half_edge_(kind == TokenizerKind::Meto ? TraversalPolicy::meto() : TraversalPolicy::edgerunner()) {}

size_t MeshEncoder::encode(const QuantizedMesh& input, Tokens& out) {
  if (input.bins > token::kMaxBins)
    throw MeshError("bins must be at most " + std::to_string(token::kMaxBins) + " (token ids are stored as int16), got " +
                    std::to_string(input.bins));
  switch (kind_) {
    case TokenizerKind::EdgeRunner:
    case TokenizerKind::Meto: return half_edge_.encode(input, out);
    case TokenizerKind::Amt: return amt_encode(input, out);
    case TokenizerKind::EdgeRunnerOpt: return optimized_.encode(input, out);
    case TokenizerKind::Naive: return naive_encode(input, out), input.face_count();
    case TokenizerKind::Bpt:
    case TokenizerKind::DeepMesh: return patch_encode(*patch_code_of(kind_), input, out);
    case TokenizerKind::EdgeRunnerCompact: return compact_.encode(input, out);
  }
  return 0;
}

size_t MeshEncoder::flipped_faces() const {
  switch (kind_) {
    case TokenizerKind::EdgeRunner:
    case TokenizerKind::Meto: return half_edge_.flipped_faces();
    case TokenizerKind::EdgeRunnerOpt: return optimized_.flipped_faces();
    default: return 0;
  }
}

TokenizedMesh MeshEncoder::tokenize(const QuantizedMesh& input) {
  TokenizedMesh out;
  out.bins = input.bins;
  out.vertices = input.vertex_count();
  out.faces = input.face_count();
  out.subsequences = encode(input, out.tokens);
  out.flipped_faces = flipped_faces();
  return out;
}

TokenizedMesh encode_mesh(TokenizerKind kind, const QuantizedMesh& input) { return MeshEncoder(kind).tokenize(input); }

TokenizedMesh tokenize(TokenizerKind kind, const PreparedMesh& mesh) {
  return encodes_as_prepared(kind, mesh) ? encode_mesh(kind, mesh.quantized) : encode_mesh(kind, tokenizer_input(kind, mesh));
}

DecodeResult detokenize(TokenizerKind kind, std::span<const int32_t> tokens, int bins) {
  switch (kind) {
    case TokenizerKind::Amt: return amt_decode(tokens);
    case TokenizerKind::Naive: return naive_decode(tokens, bins);
    case TokenizerKind::Bpt:
    case TokenizerKind::DeepMesh: return patch_decode(*patch_code_of(kind), tokens);
    case TokenizerKind::EdgeRunnerCompact: return compact_decode(tokens);
    default: return decode_edgerunner(tokens, bins);
  }
}

SequenceStats sequence_stats(TokenizerKind kind, const TokenizedMesh& t, const QuantizedMesh& input) {
  SequenceStats s;
  if (t.faces > 0) {
    s.compression_ratio = double(t.tokens.size()) / (9.0 * double(t.faces));
    s.tokens_per_face = double(t.tokens.size()) / double(t.faces);
  }
  const DecodeResult d = detokenize(kind, t.tokens, t.bins);
  s.roundtrip_exact = d.ok() && same_triangles(d.mesh, input, false);
  if (kind != TokenizerKind::Amt) s.orientation_preserved = s.roundtrip_exact && same_triangles(d.mesh, input, true);
  return s;
}

}  // namespace edgebench
