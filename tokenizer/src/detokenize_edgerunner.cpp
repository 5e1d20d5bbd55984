// EdgeRunner detokenizer (SPEC 3). Two readers build faces the same way: a fast one for
// well-formed sequences (what every encoder writes), which checks the structure in bulk, and
// the grammar-driven one, which finds the exact index and reason of the first bad token. The
// fast reader gives up at anything irregular and the grammar-driven one starts over, so both
// accept and reject exactly what the grammar does (tested on corrupted sequences).
#include <type_traits>

#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "vertex_merger.h"

namespace edgebench {
namespace {

// The decoder's state: the current face's corners as the traversal left them.
template <typename Merger>
class FaceBuilder {
 public:
  FaceBuilder(DecodeResult& r, Merger& merger, size_t tokens) : r_(r), merger_(merger) {
    r.mesh.faces.reserve(tokens / 4 * 3 + 3);
    r.mesh.coords.reserve(tokens / 4 * 3 + 9);
  }
  // B c c c c c c c c c: the first face of a sub-sequence.
  void begin(const uint16_t group[9]) {
    v0_ = merger_.index_of(group, r_.mesh.coords);
    v1_ = merger_.index_of(group + 3, r_.mesh.coords);
    v2_ = merger_.index_of(group + 6, r_.mesh.coords);
    r_.dropped_degenerate += !detail::add_face(r_.mesh.faces, v0_, v1_, v2_);
    ++r_.subsequences;
  }
  // N or P c c c: the next face across the current face's next or previous edge.
  void advance(int32_t op, const uint16_t group[3]) {
    const uint32_t w = merger_.index_of(group, r_.mesh.coords);
    if (op == token::kN) {
      r_.dropped_degenerate += !detail::add_face(r_.mesh.faces, w, v0_, v2_);
      v1_ = v0_;
    } else {
      r_.dropped_degenerate += !detail::add_face(r_.mesh.faces, w, v1_, v0_);
      v2_ = v0_;
    }
    v0_ = w;
  }

 private:
  DecodeResult& r_;
  Merger& merger_;
  uint32_t v0_ = 0, v1_ = 0, v2_ = 0;
};

// Copies n coordinates from t into group; false when one is not a coordinate id.
bool read_coordinates(const int32_t* t, int n, int bins, uint16_t* group) {
  bool ok = true;
  for (int k = 0; k < n; ++k) {
    const uint32_t q = uint32_t(t[k] - token::kCoord0);
    ok &= q < uint32_t(bins);
    group[k] = uint16_t(q);
  }
  return ok;
}

// [BOS] (B c*9 ((N|P) c*3)*)* [EOS PAD*]. Returns false, with `r` half-built, at anything else.
template <typename Merger>
bool decode_well_formed(std::span<const int32_t> tokens, int bins, Merger& merger, DecodeResult& r) {
  FaceBuilder faces(r, merger, tokens.size());
  const int32_t* t = tokens.data();
  const size_t n = tokens.size();
  size_t i = n > 0 && t[0] == token::kBos ? 1 : 0;
  uint16_t group[9];
  bool in_subsequence = false;
  for (; i < n && t[i] != token::kEos;) {
    if (t[i] == token::kB) {
      if (n - i < 10 || !read_coordinates(t + i + 1, 9, bins, group)) return false;
      faces.begin(group);
      in_subsequence = true;
      i += 10;
    } else if ((t[i] == token::kN || t[i] == token::kP) && in_subsequence) {
      if (n - i < 4 || !read_coordinates(t + i + 1, 3, bins, group)) return false;
      faces.advance(t[i], group);
      i += 4;
    } else {
      return false;
    }
  }
  for (size_t j = i + 1; j < n; ++j)
    if (t[j] != token::kPad) return false;
  return true;
}

// Token by token through the grammar: stops at the first token it refuses.
template <typename Merger>
void decode_stepwise(std::span<const int32_t> tokens, int bins, Merger& merger, DecodeResult& r) {
  FaceBuilder faces(r, merger, tokens.size());
  Grammar grammar(bins, /*expect_bos=*/false);
  size_t i = !tokens.empty() && tokens[0] == token::kBos ? 1 : 0;
  int32_t op = token::kB;
  uint16_t group[9];
  int filled = 0;
  for (; i < tokens.size(); ++i) {
    const int32_t t = tokens[i];
    if (!grammar.step(t)) {
      r.error = DecodeError{i, grammar.reject_reason(t)};
      return;
    }
    if (t == token::kB || t == token::kN || t == token::kP) {
      op = t;
      filled = 0;
      continue;
    }
    if (!token::is_coordinate(t, bins)) continue;  // EOS, PAD
    group[filled++] = uint16_t(t - token::kCoord0);
    if (!grammar.at_boundary()) continue;
    if (op == token::kB)
      faces.begin(group);
    else
      faces.advance(op, group);
  }
  if (!grammar.at_boundary() && !grammar.finished())
    r.error = DecodeError{tokens.size(), "sequence ends inside a vertex group (truncated)"};
}

}  // namespace

DecodeResult decode_edgerunner(std::span<const int32_t> tokens, int bins) {
  DecodeResult r;
  r.mesh.bins = bins;
  const size_t expected_vertices = tokens.size() / 8 + 8;  // about F / 2 + 2 per sub-sequence
  detail::with_vertex_merger(bins, expected_vertices, [&](auto& merger) {
    if (decode_well_formed(tokens, bins, merger, r)) return;
    r = DecodeResult{};
    r.mesh.bins = bins;
    std::remove_reference_t<decltype(merger)> fresh(expected_vertices);
    decode_stepwise(tokens, bins, fresh, r);
  });
  return r;
}

}  // namespace edgebench
