// BPT's and DeepMesh's preparation (SPEC-NOTES "BPT and DeepMesh"): their data_utils.process_mesh.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {

// data_utils.process_mesh without augmentation, in float64 as numpy runs it: axes to (z, x, y),
// the box centred (over every given vertex), scaled by 2 * 0.95 / (longest side + 1e-6),
// discretized to `bins` over [-1, 1] (round half to even, clipped), equal bins merged
// (np.unique), vertices ordered by (block of 32 bins, z, y, x) in that frame with the public
// code's block id (b2 * 16 + b1 * 4 + b0 even where blocks exceed 4: a sort key, reproduced),
// faces with a repeated vertex dropped (networkx finds no 3-cycle in them), each face rotated
// to start at its lowest index (winding kept), faces stably sorted by their sorted indices
// (duplicates kept), unreferenced vertices dropped. to_mesh then turns the axes back.
QuantizedMesh patch_prepare(std::span<const double> p, std::span<const uint32_t> input_faces, int bins) {
  const size_t n = p.size() / 3;
  for (uint32_t v : input_faces)
    if (v >= n) throw MeshError("a face indexes vertex " + std::to_string(v) + " of " + std::to_string(n));
  QuantizedMesh out;
  out.bins = bins;
  if (n == 0) return out;
  std::vector<std::array<double, 3>> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = {p[3 * i + 2], p[3 * i], p[3 * i + 1]};
  auto box = [&](std::array<double, 3>& lo, std::array<double, 3>& hi) {
    lo = hi = w[0];
    for (const auto& v : w)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  };
  std::array<double, 3> lo, hi;
  box(lo, hi);
  for (auto& v : w)
    for (int a = 0; a < 3; ++a) v[a] -= 0.5 * (lo[a] + hi[a]);
  box(lo, hi);
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) + 1e-6;
  std::vector<std::array<int32_t, 3>> q(n);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      double t = (2.0 * 0.95 * w[i][a]) / extent;
      t = (t - -1.0) / 2.0 * double(bins) - 0.5;
      q[i][a] = int32_t(std::clamp(std::nearbyint(t), 0.0, double(bins - 1)));  // half to even, as np.round
    }
  // np.unique(axis=0): sorted rows; then the block-first order over them.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return std::tie(q[a], a) < std::tie(q[b], b); });
  std::vector<uint32_t> unique_of(n);
  std::vector<std::array<int32_t, 3>> unique;
  for (size_t k = 0; k < n; ++k) {
    if (k == 0 || q[order[k]] != q[order[k - 1]]) unique.push_back(q[order[k]]);
    unique_of[order[k]] = uint32_t(unique.size() - 1);
  }
  auto block_key = [](const std::array<int32_t, 3>& v) { return (v[2] / 32) * 16 + (v[1] / 32) * 4 + v[0] / 32; };
  std::vector<uint32_t> sorted(unique.size());
  std::iota(sorted.begin(), sorted.end(), 0u);
  std::sort(sorted.begin(), sorted.end(), [&](uint32_t a, uint32_t b) {
    const auto &u = unique[a], &v = unique[b];
    return std::make_tuple(block_key(u), u[2], u[1], u[0]) < std::make_tuple(block_key(v), v[2], v[1], v[0]);
  });
  std::vector<uint32_t> rank(unique.size());
  for (uint32_t i = 0; i < sorted.size(); ++i) rank[sorted[i]] = i;
  std::vector<std::array<uint32_t, 3>> faces;
  for (size_t f = 0; f + 2 < input_faces.size(); f += 3) {
    std::array<uint32_t, 3> t{rank[unique_of[input_faces[f]]], rank[unique_of[input_faces[f + 1]]], rank[unique_of[input_faces[f + 2]]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  auto sorted_key = [](std::array<uint32_t, 3> t) {
    std::sort(t.begin(), t.end());
    return t;
  };
  std::stable_sort(faces.begin(), faces.end(), [&](const auto& a, const auto& b) { return sorted_key(a) < sorted_key(b); });
  std::vector<uint32_t> index(unique.size(), UINT32_MAX);
  for (const auto& t : faces)
    for (uint32_t v : t) index[v] = 0;
  uint32_t next = 0;
  for (uint32_t v = 0; v < unique.size(); ++v) {
    if (index[v] == UINT32_MAX) continue;
    index[v] = next++;
    const auto& c = unique[sorted[v]];
    out.coords.insert(out.coords.end(), {uint16_t(c[1]), uint16_t(c[2]), uint16_t(c[0])});  // back to (x, y, z)
  }
  for (const auto& t : faces)
    for (uint32_t v : t) out.faces.push_back(index[v]);
  return out;
}

QuantizedMesh patch_prepare(const Mesh& welded, int bins) {
  const std::vector<double> positions(welded.positions.begin(), welded.positions.end());
  return patch_prepare(positions, welded.faces, bins);
}

}  // namespace edgebench
