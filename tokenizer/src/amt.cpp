// MeshAnythingV2's adjacent mesh tokenization (SPEC 4) in O(F log F) instead of O(F^2).
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include "edgebench/core/clean.h"
#include "edgebench/core/edge_groups.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "halfedge_mesh.h"
#include "vertex_merger.h"

namespace edgebench {
namespace {

// AMT's normalization and quantization, in float64 as numpy does it. The box is that of the
// vertices the faces use: the pipeline hands AMT a cleaned mesh, which has no other vertices,
// and arrays from Python get the same box as that mesh would.
std::vector<std::array<int32_t, 3>> amt_quantize(std::span<const double> p, std::span<const uint32_t> faces) {
  const size_t n = p.size() / 3;
  std::vector<uint8_t> used(n, 0);
  for (uint32_t v : faces)
    if (v < n) used[v] = 1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool first = true;
  for (size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = first ? p[3 * i + a] : std::min(lo[a], p[3 * i + a]);
      hi[a] = first ? p[3 * i + a] : std::max(hi[a], p[3 * i + a]);
    }
    first = false;
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  std::vector<std::array<int32_t, 3>> q(n);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      double x = p[3 * i + a] - (lo[a] + hi[a]) / 2;
      if (extent > 0) x /= extent;
      x = std::clamp(x, -0.5, 0.5);
      double scaled = (x + 0.5) * kAmtBins - 0.5;
      q[i][a] = int32_t(std::clamp(std::nearbyint(scaled), 0.0, double(kAmtBins - 1)));  // half to even
    }
  }
  return q;
}


}  // namespace

QuantizedMesh amt_prepare(const Mesh& welded) {
  const std::vector<double> positions(welded.positions.begin(), welded.positions.end());
  return amt_prepare(positions, welded.faces);
}

QuantizedMesh amt_prepare(std::span<const double> positions, std::span<const uint32_t> input_faces) {
  const auto q = amt_quantize(positions, input_faces);
  // Merge equal bins, drop zero-area faces; duplicates go after sorting (the order is canonical).
  std::unordered_map<uint64_t, uint32_t> bin_to_vertex;
  std::vector<uint32_t> target(q.size());
  std::vector<std::array<int32_t, 3>> unique;
  for (size_t i = 0; i < q.size(); ++i) {
    const uint64_t key = uint64_t(q[i][0]) << 32 | uint64_t(q[i][1]) << 16 | uint64_t(q[i][2]);
    auto [it, inserted] = bin_to_vertex.try_emplace(key, uint32_t(unique.size()));
    if (inserted) unique.push_back(q[i]);
    target[i] = it->second;
  }
  std::vector<std::array<uint32_t, 3>> faces;
  for (size_t f = 0; f + 2 < input_faces.size(); f += 3) {
    if (input_faces[f] >= q.size() || input_faces[f + 1] >= q.size() || input_faces[f + 2] >= q.size())
      throw MeshError("face " + std::to_string(f / 3) + " indexes a vertex out of range");
    std::array<uint32_t, 3> t{target[input_faces[f]], target[input_faces[f + 1]], target[input_faces[f + 2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || collinear(unique[t[0]].data(), unique[t[1]].data(), unique[t[2]].data())) continue;
    faces.push_back(t);
  }
  // Referenced vertices sorted by z, then y, then x (np.lexsort of the vertex columns).
  std::vector<uint32_t> used;
  std::vector<uint8_t> referenced(unique.size(), 0);
  for (auto& t : faces)
    for (uint32_t v : t) referenced[v] = 1;
  for (uint32_t v = 0; v < unique.size(); ++v)
    if (referenced[v]) used.push_back(v);
  std::sort(used.begin(), used.end(), [&](uint32_t a, uint32_t b) {
    const auto &p = unique[a], &r = unique[b];
    return std::tie(p[2], p[1], p[0]) < std::tie(r[2], r[1], r[0]);
  });
  std::vector<uint32_t> rank(unique.size());
  QuantizedMesh out;
  out.bins = kAmtBins;
  for (uint32_t i = 0; i < used.size(); ++i) {
    rank[used[i]] = i;
    for (int a = 0; a < 3; ++a) out.coords.push_back(uint16_t(unique[used[i]][a]));
  }
  for (auto& t : faces) {
    for (auto& v : t) v = rank[v];
    std::sort(t.begin(), t.end());
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());  // duplicate vertex sets
  for (auto& t : faces) out.faces.insert(out.faces.end(), t.begin(), t.end());
  return out;
}

size_t amt_encode(const QuantizedMesh& m, Tokens& out) {
  out.clear();
  const uint32_t F = uint32_t(m.face_count());
  if (F == 0) return 0;
  // Every edge (lo < hi) with the faces on it by third vertex: edge_groups orders the edges,
  // then each edge's few half-edges are sorted by the corner they do not touch (stable: h
  // breaks ties, as in first sight).
  const uint32_t* tri = m.faces.data();
  const size_t V = m.vertex_count();
  EdgeGroups groups;
  edge_groups(m.faces, V, groups);
  std::vector<uint32_t>& edges = groups.halfedges;
  auto third_of = [tri](uint32_t h) { return tri[h]; };
  for_each_edge_group(groups, [&](size_t first, size_t count) {
    uint32_t* begin = edges.data() + first;
    auto by_third = [&](uint32_t a, uint32_t b) { return third_of(a) < third_of(b); };
    if (count > 16) return std::stable_sort(begin, begin + count, by_third);
    for (uint32_t* i = begin + 1; i < begin + count; ++i)  // insertion sort: a manifold edge has two
      for (uint32_t* j = i; j > begin && by_third(*j, *(j - 1)); --j) std::swap(*j, *(j - 1));
  });
  auto hi_at = [&](size_t i) { return edge_higher(groups.edge[i]); };
  std::vector<uint32_t> first_edge(V + 1, 0);  // edges of lo = v: positions [first_edge[v], first_edge[v + 1])
  for (uint64_t e : groups.edge) ++first_edge[edge_lower(e) + 1];
  std::partial_sum(first_edge.begin(), first_edge.end(), first_edge.begin());

  std::vector<uint8_t> visited(F, 0);
  auto emit = [&](uint32_t v) {
    for (int a = 0; a < 3; ++a) out.push_back(token::kCoord0 + m.coords[3 * size_t(v) + a]);
  };
  // The unvisited face on edge {x, y} with the lowest third vertex; F when there is none.
  auto next_face = [&](uint32_t x, uint32_t y, uint32_t& third) -> uint32_t {
    const uint32_t lo = std::min(x, y), hi = std::max(x, y);
    size_t i = first_edge[lo], end = first_edge[lo + 1];
    for (size_t n = end - i; n > 0;) {  // the first position of lo's bucket whose edge ends at hi or beyond
      const size_t half = n / 2;
      if (hi_at(i + half) < hi) i += half + 1, n -= half + 1;
      else n = half;
    }
    for (; i < end && hi_at(i) == hi; ++i)
      if (!visited[edges[i] / 3]) return third = third_of(edges[i]), edges[i] / 3;
    return F;
  };

  out.reserve(3 * size_t(F) + 16);
  size_t strips = 0;
  uint32_t lowest = 0, remaining = F;
  while (remaining > 0) {
    while (visited[lowest]) ++lowest;
    if (strips++ > 0) out.push_back(token::kB);
    visited[lowest] = 1;
    --remaining;
    uint32_t prev = m.faces[3 * lowest + 1], last = m.faces[3 * lowest + 2], third = 0;
    for (int k = 0; k < 3; ++k) emit(m.faces[3 * lowest + k]);
    for (uint32_t f; remaining > 0 && (f = next_face(prev, last, third)) < F;) {
      visited[f] = 1;
      --remaining;
      emit(third);
      prev = last;
      last = third;
    }
  }
  return strips;
}

std::vector<int32_t> amt_to_raw(std::span<const int32_t> tokens) {
  std::vector<int32_t> raw;
  raw.reserve(tokens.size());
  for (int32_t t : tokens) {
    if (t == token::kB) raw.push_back(kAmtBins);
    else if (token::is_coordinate(t, kAmtBins)) raw.push_back(t - token::kCoord0);
  }
  return raw;
}

DecodeResult amt_decode(std::span<const int32_t> tokens) {
  DecodeResult r;
  r.mesh.bins = kAmtBins;
  size_t i, end;
  if ((r.error = detail::sequence_body(tokens, i, end))) return r;
  detail::VertexMerger<uint32_t> merger(tokens.size() / 3 + 8);  // 128 bins
  uint16_t group[3];
  int filled = 0;
  size_t strip_vertices = 0;
  uint32_t a = 0, b = 0;
  auto fail = [&](size_t at, std::string why) { r.error = DecodeError{at, std::move(why)}; return r; };
  for (; i < end; ++i) {
    const int32_t t = tokens[i];
    if (t == token::kB) {
      if (filled != 0 || strip_vertices < 3) return fail(i, "separator inside an incomplete strip");
      strip_vertices = 0;
      continue;
    }
    if (!token::is_coordinate(t, kAmtBins))
      return fail(i, "token " + std::to_string(t) + " is neither an AMT coordinate (6..133) nor the separator (5)");
    group[filled++] = uint16_t(t - token::kCoord0);
    if (filled < 3) continue;
    filled = 0;
    const uint32_t w = merger.index_of(group, r.mesh.coords);
    if (strip_vertices == 0) ++r.subsequences;
    if (++strip_vertices >= 3) r.dropped_degenerate += !detail::add_face(r.mesh.faces, a, b, w);
    a = b;
    b = w;
  }
  if (filled != 0 || (strip_vertices > 0 && strip_vertices < 3)) return fail(end, "sequence ends inside a strip (truncated)");
  return r;
}

}  // namespace edgebench
