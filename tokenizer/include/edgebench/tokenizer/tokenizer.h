// The tokenizers and their detokenizers, all writing EdgeRunner model ids (SPEC 2-4). What
// each one is, is said once: in tokenizer_table() (tokenizer.cpp). Commands, the Python module,
// help texts and docs take their lists from it (tests/test_tokenizer_table.cpp checks the docs).
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "edgebench/core/mesh.h"
#include "edgebench/core/quantize.h"
#include "edgebench/tokenizer/vocabulary.h"

namespace edgebench {

enum class TokenizerKind { EdgeRunner, Meto, Amt, Naive, EdgeRunnerOpt, Bpt, DeepMesh, EdgeRunnerCompact };

struct TokenizerInfo {
  TokenizerKind kind;
  std::string_view name;
  int fixed_bins;              // bins its coordinates always use (AMT: 128); 0: the quantization's
  bool keeps_orientation;      // every decoded face has its input winding, on every mesh
  std::string_view summary;    // one line: what it is
  std::string_view encoder;    // the walk, and its cost
  std::string_view decoder;
  std::string_view raw_ids;    // the public code's own numbering (--raw), or "none"
  // A decoded mesh's frame: its source's box centred, longest side 2 * frame_bound (SPEC 1's
  // default bound 0.95; AMT's [-0.5, 0.5] at 128 bins decodes into [-1, 1]). eval maps token
  // predictions back into the reference's frame with it.
  double frame_bound;
};

// Every tokenizer, in the order commands list them (stats, report table1).
std::span<const TokenizerInfo> tokenizer_table();
const TokenizerInfo& tokenizer_info(TokenizerKind kind);
std::string_view tokenizer_name(TokenizerKind kind);
std::optional<TokenizerKind> parse_tokenizer_name(std::string_view name);
const std::vector<TokenizerKind>& all_tokenizers();
// "amt, edgerunner, meto, naive, edgerunner-opt" (any separator), for help texts and errors.
std::string tokenizer_names(std::string_view separator = ", ");
// "unknown tokenizer 'NAME' (amt, edgerunner, ...)": the one error text for a bad name.
std::string unknown_tokenizer_message(std::string_view name);
// The bins of the coordinates a tokenizer writes when the mesh was quantized to `bins`.
int tokenizer_bins(TokenizerKind kind, int bins);

// --- half-edge traversal (edgerunner, meto) -------------------------------------------------

enum class TwinRule {
  FirstTwoAnyWinding,     // meto: the first two faces on an undirected edge, flipped if needed
  OppositeDirectionOnly,  // edgerunner: pair only half-edges (s, e) and (e, s)
};

// The order in which faces are tried as the start of a new sub-sequence.
enum class FaceOrder {
  MetoCentroid,  // faces by centroid (y, z, x); components numbered in that order; by (component, centroid)
  AsGiven,       // the mesh's own face order
};

// Which half-edge of a start face begins its sub-sequence.
enum class StartEdge {
  MetoBorderFirst,  // a border half-edge, else the one whose opposite corner is nearest its twin's
  FaceFirst,        // half-edge 3f: the face's first corner is the opposite corner
};

struct TraversalPolicy {
  TwinRule twins = TwinRule::OppositeDirectionOnly;
  bool shorter_loop_first = false;  // meto: at S, continue on the side with the shorter border loop
  FaceOrder face_order = FaceOrder::MetoCentroid;
  StartEdge start_edge = StartEdge::MetoBorderFirst;

  static TraversalPolicy edgerunner() { return {TwinRule::OppositeDirectionOnly, false}; }
  static TraversalPolicy meto() { return {TwinRule::FirstTwoAnyWinding, true}; }
};

namespace detail {
struct TraversalScratch;
struct StripScratch;
}  // namespace detail

// Reusable encoder: keeps its buffers between calls, so encoding many meshes allocates only
// when a mesh is larger than every earlier one. Cost: O(V + F log F) (one sort of the faces by
// centroid; MetoCentroid only), and with shorter_loop_first meto's loop walks at every S. The
// mesh must be clean (no face with a repeated vertex, no
// duplicate face); indices must be in range. Throws MeshError otherwise.
class HalfEdgeEncoder {
 public:
  explicit HalfEdgeEncoder(TraversalPolicy policy = TraversalPolicy::edgerunner());
  ~HalfEdgeEncoder();
  HalfEdgeEncoder(HalfEdgeEncoder&&) noexcept;
  HalfEdgeEncoder& operator=(HalfEdgeEncoder&&) noexcept;
  // Appends nothing else: `out` is cleared first. Returns the number of sub-sequences.
  size_t encode(const QuantizedMesh& mesh, Tokens& out);
  // The same walk, its faces reported to `sink` instead of written as tokens (the tokens of
  // another coding: edgerunner-compact). Defined in the library's src/halfedge_walk.h, which
  // says what a sink is. Returns the number of sub-sequences.
  template <class Sink>
  size_t walk(const QuantizedMesh& mesh, Sink& sink);
  // Faces the last encode flipped to pair them (only TwinRule::FirstTwoAnyWinding flips).
  size_t flipped_faces() const;

 private:
  bool prepare_walk(const QuantizedMesh& mesh);  // checks, twins, face order; false without faces
  TraversalPolicy policy_;
  std::unique_ptr<detail::TraversalScratch> scratch_;
};

// Greedy generalized strips (traversal_opt.cpp), lowest unvisited degree first. Same
// vocabulary, grammar and decoder as edgerunner; every face keeps its winding, unless
// `allow_flips`: then a strip may also cross to a neighbour wound the same way, entering it
// flipped (flipped_faces() counts them). Cost: O(V + F). Returns the number of sub-sequences.
class StripEncoder {
 public:
  explicit StripEncoder(bool allow_flips = false);
  ~StripEncoder();
  StripEncoder(StripEncoder&&) noexcept;
  StripEncoder& operator=(StripEncoder&&) noexcept;
  size_t encode(const QuantizedMesh& mesh, Tokens& out);
  size_t flipped_faces() const { return flipped_; }

 private:
  std::unique_ptr<detail::StripScratch> scratch_;
  bool allow_flips_;
  size_t flipped_ = 0;
};

// edgerunner-opt: per mesh, the fewer sub-sequences of the two walks that keep every face's
// winding (strips and the edgerunner traversal; ties: strips), unless that is more than meto's
// walk needs: then the fewer of meto's and strips that may flip faces (ties: meto;
// flipped_faces() counts the flips). So it never needs more sub-sequences than meto or edgerunner, and flips faces only
// where the input's winding is inconsistent and keeping it would cost more than meto.
// Cost: three or four encoders, O(V + F log F).
class OptimizedEncoder {
 public:
  // `out` is cleared first. Returns the number of sub-sequences.
  size_t encode(const QuantizedMesh& mesh, Tokens& out);
  // Faces whose winding the last sequence reverses (0 unless a flipping walk won).
  size_t flipped_faces() const { return flipped_; }

 private:
  StripEncoder strips_, flipping_strips_{true};
  HalfEdgeEncoder edgerunner_{TraversalPolicy::edgerunner()}, meto_{TraversalPolicy::meto()};
  Tokens candidate_, meto_tokens_;
  size_t flipped_ = 0;
};

// edgerunner-compact (SPEC-NOTES "edgerunner-compact"): the edgerunner walk (winding kept),
// each vertex re-coded at 128 bins as one token where the parallelogram rule predicts it within
// 8 bins (the step's N/P fused in), else its offset in the current block, else block and offset.
// Cost: the walk's; the coding runs inside it, O(1) a face. Returns the number of sub-sequences.
class CompactEncoder {
 public:
  CompactEncoder();
  size_t encode(const QuantizedMesh& mesh, Tokens& out);  // mesh.bins must be 128

 private:
  HalfEdgeEncoder walk_;
  std::vector<uint64_t> coded_;  // each vertex's coordinates and block/offset, kept between calls
};

// --- decoding --------------------------------------------------------------------------------

struct DecodeError {
  size_t index = 0;     // position of the first bad token in the given sequence
  std::string reason;
};

struct DecodeResult {
  QuantizedMesh mesh;                // what decoded before the first error, vertices merged
  std::optional<DecodeError> error;  // empty when the whole sequence is valid
  size_t subsequences = 0;
  size_t dropped_degenerate = 0;     // decoded faces with two equal corners (never from our encoders)
  bool ok() const { return !error.has_value(); }
};

// EdgeRunner detokenizer (edgerunner and meto). Accepts any int sequence: a leading BOS and a
// trailing EOS (plus PAD after it) are optional. Never throws on bad tokens.
// Cost: O(tokens) with one hash insertion per emitted vertex.
DecodeResult decode_edgerunner(std::span<const int32_t> tokens, int bins = token::kDefaultBins);

// --- AMT (MeshAnythingV2) ----------------------------------------------------------------------

constexpr int kAmtBins = 128;

// AMT's own preparation of a welded float mesh: normalize into [-0.5, 0.5] by the longest side,
// quantize to 128 bins (round half to even, as numpy), merge, drop zero-area and duplicate faces,
// sort vertices by z, y, x, sort each face's indices and the faces. Orientation is lost.
// The double overload exists because AMT's reference runs in float64 on float64 inputs.
QuantizedMesh amt_prepare(const Mesh& welded);
QuantizedMesh amt_prepare(std::span<const double> positions, std::span<const uint32_t> faces);

// Strips of adjacent faces; coordinate q -> id 6 + q, separator -> B (5).
// Cost: O(F) after an O(F) adjacency build. Returns the number of strips.
size_t amt_encode(const QuantizedMesh& amt_mesh, Tokens& out);
DecodeResult amt_decode(std::span<const int32_t> tokens);
// MeshAnythingV2's own numbering: coordinates 0..127, separator 128.
std::vector<int32_t> amt_to_raw(std::span<const int32_t> tokens);

// --- naive (PolyGen) ---------------------------------------------------------------------------

// Vertices sorted by z, y, x; each face rotated to start at its lowest index (winding kept);
// faces sorted lexicographically; 9 coordinates per face. Cost: O(F log F).
void naive_encode(const QuantizedMesh& mesh, Tokens& out);
DecodeResult naive_decode(std::span<const int32_t> tokens, int bins = token::kDefaultBins);

// --- BPT and DeepMesh (whaohan/bpt, zhaorw02/DeepMesh; SPEC-NOTES "BPT and DeepMesh") --------

// A block/offset code: a coordinate q in 0..bins-1 is written as one digit per level (coarsest
// first, sizes[l] values each, their product = bins), and a vertex's digits at one level as one
// code: the level's base + mixed radix (x slowest). BPT: block 8, offset 16 (128 bins); DeepMesh:
// patch 4, block 8, offset 16 (512 bins). After the levels come the patch-start codes (the
// first level again, shifted). Model id = code + 6 (PAD, BOS, EOS as SPEC 2).
struct PatchCode {
  std::string_view name;
  int bins;
  int levels;
  std::array<int32_t, 3> sizes;
};
const PatchCode& bpt_code();
const PatchCode& deepmesh_code();
int32_t patch_start_base(const PatchCode& code);      // BPT 4,608; DeepMesh 4,672
int32_t patch_code_vocabulary(const PatchCode& code);  // codes 0..this-1: BPT 5,120; DeepMesh 4,736

// Their data_utils.process_mesh (no augmentation) on a float mesh, in float64: axes (z, x, y),
// the box centred, scaled to 0.95 of [-1, 1] by the longest side, `bins` bins (half to even),
// equal bins merged, vertices by (block of 32 bins, z, y, x), faces with a repeated vertex
// dropped (zero-area and duplicate faces kept), each rotated to its lowest index (winding
// kept), faces stably sorted by their sorted indices, unused vertices dropped; axes back to
// (x, y, z). Cost: O(V log V + F log F).
QuantizedMesh patch_prepare(std::span<const double> positions, std::span<const uint32_t> faces, int bins);
QuantizedMesh patch_prepare(const Mesh& welded, int bins);

// Their patchified_mesh: `rows` gets, per patch, the centre, the walk around it and kPatchEnd.
// Returns the number of patches. Cost: O(V + F log F) (the public code's is quadratic in F).
constexpr uint32_t kPatchEnd = UINT32_MAX;
size_t patch_walk(const QuantizedMesh& mesh, std::vector<uint32_t>& rows);
// patch_walk, then get_block_representation (compressed, patch-start codes). The mesh must be
// quantized to code.bins. Returns the number of patches. Cost: patch_walk's plus O(tokens).
size_t patch_encode(const PatchCode& code, const QuantizedMesh& mesh, Tokens& out);
// Their deserialize: every patch a fan around its centre; vertices merged. Stops at the first
// token PatchGrammar refuses (error set), keeping what decoded before. Cost: O(tokens).
DecodeResult patch_decode(const PatchCode& code, std::span<const int32_t> tokens);
// The code of a patch tokenizer (bpt, deepmesh), or nullptr.
const PatchCode* patch_code_of(TokenizerKind kind);

// --- edgerunner-compact's decoder (its encoder: CompactEncoder above) ----------------------------

// EdgeRunner's faces from CompactGrammar's state; vertices merged. Stops at the first token the
// grammar refuses, keeping what decoded before. Cost: O(tokens).
DecodeResult compact_decode(std::span<const int32_t> tokens);

// --- one entry point for all of them -------------------------------------------------------------

struct TokenizedMesh {
  Tokens tokens;
  int bins = 0;               // of the coordinates in `tokens` (AMT: 128)
  size_t vertices = 0;        // of the mesh that was encoded (AMT: after its own preparation)
  size_t faces = 0;
  size_t subsequences = 0;    // B tokens; AMT: separators + 1; naive: one per face
  size_t flipped_faces = 0;   // faces whose winding the sequence reverses (meto; edgerunner-opt
                              // only where it takes meto's walk, see tokenizer_table)
};

// True for the tokenizers that prepare their own input from the welded float mesh (AMT, BPT,
// DeepMesh: amt_prepare, patch_prepare); the others encode SPEC 1's quantized mesh.
bool prepares_own_input(TokenizerKind kind);
// The same for float arrays (positions x, y, z; triangles), which the Python module passes.
QuantizedMesh own_input(TokenizerKind kind, std::span<const double> positions, std::span<const uint32_t> faces);
// The mesh a tokenizer encodes, which a round trip must give back: its own preparation of the
// welded float mesh where it has one, else mesh.quantized, or for a tokenizer of fixed bins
// (edgerunner-compact: 128) the welded mesh under the same normalization quantized to them.
QuantizedMesh tokenizer_input(TokenizerKind kind, const PreparedMesh& mesh);
// Any tokenizer as one reusable encoder (buffers kept between calls): what encode_mesh and the
// timed Table 1 passes run. encode() takes exactly the tokenizer's input (for AMT: a mesh from
// amt_prepare), clears `out` and returns the number of sub-sequences.
class MeshEncoder {
 public:
  explicit MeshEncoder(TokenizerKind kind);
  size_t encode(const QuantizedMesh& input, Tokens& out);
  size_t flipped_faces() const;  // of the last encode
  // encode() with what it encoded: bins, vertices, faces, sub-sequences, flips.
  TokenizedMesh tokenize(const QuantizedMesh& input);

 private:
  TokenizerKind kind_;
  HalfEdgeEncoder half_edge_;
  OptimizedEncoder optimized_;
  CompactEncoder compact_;
};

// MeshEncoder(kind).tokenize(input).
TokenizedMesh encode_mesh(TokenizerKind kind, const QuantizedMesh& input);
// encode_mesh(kind, tokenizer_input(kind, mesh)) without copying the quantized mesh.
TokenizedMesh tokenize(TokenizerKind kind, const PreparedMesh& mesh);
DecodeResult detokenize(TokenizerKind kind, std::span<const int32_t> tokens, int bins = token::kDefaultBins);

// Per-mesh figures of a sequence (Table 1, `tokenize`'s JSON, prep's sample metadata, Python).
struct SequenceStats {
  double compression_ratio = 0;  // tokens / (9 F); 0 without faces
  double tokens_per_face = 0;
  bool roundtrip_exact = false;  // decodes to the input's triangle set
  std::optional<bool> orientation_preserved;  // and with its winding; empty when the tokenizer drops winding
};
// Decodes `t` and compares it with `input`, the mesh it was encoded from. Cost: one decode and
// two O(F log F) comparisons.
SequenceStats sequence_stats(TokenizerKind kind, const TokenizedMesh& t, const QuantizedMesh& input);

// --- comparing meshes ---------------------------------------------------------------------------

// True when both meshes hold the same multiset of triangles by vertex coordinates.
// `oriented`: each triangle's cyclic vertex order must match too. Cost: O(F log F).
bool same_triangles(const QuantizedMesh& a, const QuantizedMesh& b, bool oriented);

// Hash of the multiset of unoriented coordinate triangles: equal for meshes that
// same_triangles(a, b, false) calls equal, whatever their vertex or face order.
uint64_t content_hash(const QuantizedMesh& mesh);

// A mesh's shape in 18 numbers on its quantization grid: face and vertex count, surface area,
// the area-weighted centroid and central second moments (xx yy zz xy xz yz), the bounding box.
// Cost: O(V + F).
using ShapeSignature = std::array<double, 18>;
ShapeSignature shape_signature(const QuantizedMesh& mesh);

// True when two signatures describe the same shape up to `bins` of vertex movement: face counts
// within 3% (at least 2), area within 3%, centroid, box and spread within `bins`. A copy that
// another tool re-quantized (gltfpack, Draco) passes; so do shapes that are the same within
// `bins` (one billboard with two textures, a cube from two formats).
bool same_shape(const ShapeSignature& a, const ShapeSignature& b, double bins = 2);

}  // namespace edgebench
