// EdgeRunner detokenizer (SPEC 3), driven by the grammar so it rejects what the grammar rejects.
#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "vertex_merger.h"

namespace edgebench {

DecodeResult decode_edgerunner(std::span<const int32_t> tokens, int bins) {
  DecodeResult r;
  r.mesh.bins = bins;
  Grammar grammar(bins, /*expect_bos=*/false);
  detail::VertexMerger merger(tokens.size() / 4 + 8);
  auto& coords = r.mesh.coords;
  auto& faces = r.mesh.faces;
  r.mesh.faces.reserve(tokens.size() / 4 * 3 + 3);

  size_t i = !tokens.empty() && tokens[0] == token::kBos ? 1 : 0;
  int32_t op = token::kB;
  uint16_t group[9];
  int filled = 0;
  uint32_t v0 = 0, v1 = 0, v2 = 0;
  for (; i < tokens.size(); ++i) {
    const int32_t t = tokens[i];
    if (!grammar.step(t)) {
      r.error = DecodeError{i, grammar.reject_reason(t)};
      return r;
    }
    if (t == token::kB || t == token::kN || t == token::kP) {
      op = t;
      filled = 0;
      continue;
    }
    if (!token::is_coordinate(t, bins)) continue;  // EOS, PAD
    group[filled++] = uint16_t(t - token::kCoord0);
    if (!grammar.at_boundary()) continue;
    if (op == token::kB) {
      v0 = merger.index_of(group, coords);
      v1 = merger.index_of(group + 3, coords);
      v2 = merger.index_of(group + 6, coords);
      r.dropped_degenerate += !detail::add_face(faces, v0, v1, v2);
      ++r.subsequences;
      continue;
    }
    const uint32_t w = merger.index_of(group, coords);
    if (op == token::kN) {
      r.dropped_degenerate += !detail::add_face(faces, w, v0, v2);
      v1 = v0;
    } else {
      r.dropped_degenerate += !detail::add_face(faces, w, v1, v0);
      v2 = v0;
    }
    v0 = w;
  }
  if (!grammar.at_boundary() && !grammar.finished())
    r.error = DecodeError{tokens.size(), "sequence ends inside a vertex group (truncated)"};
  return r;
}

}  // namespace edgebench
