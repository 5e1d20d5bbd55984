// Naive tokenization (PolyGen ordering): 9 coordinates per face.
#include <algorithm>
#include <array>
#include <numeric>
#include <tuple>

#include "edgebench/tokenizer/tokenizer.h"
#include "halfedge_mesh.h"
#include "vertex_merger.h"

namespace edgebench {

void naive_encode(const QuantizedMesh& m, Tokens& out) {
  detail::check_tokenizer_input(m);
  out.clear();
  const size_t V = m.vertex_count(), F = m.face_count();
  std::vector<uint32_t> by_zyx(V);
  std::iota(by_zyx.begin(), by_zyx.end(), 0u);
  auto c = [&](uint32_t v, int a) { return m.coords[3 * size_t(v) + a]; };
  std::sort(by_zyx.begin(), by_zyx.end(), [&](uint32_t a, uint32_t b) {
    return std::make_tuple(c(a, 2), c(a, 1), c(a, 0), a) < std::make_tuple(c(b, 2), c(b, 1), c(b, 0), b);
  });
  std::vector<uint32_t> rank(V);
  for (uint32_t i = 0; i < V; ++i) rank[by_zyx[i]] = i;
  std::vector<std::array<uint32_t, 3>> faces(F);
  for (size_t f = 0; f < F; ++f) {
    std::array<uint32_t, 3> t{rank[m.faces[3 * f]], rank[m.faces[3 * f + 1]], rank[m.faces[3 * f + 2]]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // winding kept
    faces[f] = t;
  }
  std::sort(faces.begin(), faces.end());
  out.reserve(9 * F);
  for (const auto& t : faces)
    for (uint32_t v : t)
      for (int a = 0; a < 3; ++a) out.push_back(token::kCoord0 + c(by_zyx[v], a));
}

DecodeResult naive_decode(std::span<const int32_t> tokens, int bins) {
  DecodeResult r;
  r.mesh.bins = bins;
  size_t i, end;
  if ((r.error = detail::sequence_body(tokens, i, end))) return r;
  detail::with_vertex_merger(bins, tokens.size() / 6 + 8, [&](auto& merger) {
    uint16_t group[9];
    int filled = 0;
    for (; i < end; ++i) {
      const int32_t t = tokens[i];
      if (!token::is_coordinate(t, bins)) {
        r.error = DecodeError{i, "token " + std::to_string(t) + " is not a coordinate (6.." +
                                     std::to_string(token::kCoord0 + bins - 1) + ")"};
        return;
      }
      group[filled++] = uint16_t(t - token::kCoord0);
      if (filled < 9) continue;
      filled = 0;
      const uint32_t a = merger.index_of(group, r.mesh.coords), b = merger.index_of(group + 3, r.mesh.coords),
                     c = merger.index_of(group + 6, r.mesh.coords);
      r.dropped_degenerate += !detail::add_face(r.mesh.faces, a, b, c);
      ++r.subsequences;
    }
    if (filled != 0) r.error = DecodeError{end, "sequence ends inside a face (truncated)"};
  });
  return r;
}

}  // namespace edgebench
