#include "halfedge_mesh.h"

#include <algorithm>
#include <string>

namespace edgebench::detail {

void sort_halfedges_by_edge(std::span<const uint32_t> faces, size_t vertex_count, std::vector<uint32_t>& order,
                            std::vector<uint64_t>& keys, std::vector<uint32_t>& count) {
  const size_t n = faces.size();
  // Half-edge 3f + j runs between the face's other two corners (SPEC 3).
  auto for_each_edge = [&](auto&& fn) {
    for (size_t f = 0; 3 * f < n; ++f) {
      const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
      fn(uint32_t(3 * f), std::min(b, c), std::max(b, c));
      fn(uint32_t(3 * f + 1), std::min(c, a), std::max(c, a));
      fn(uint32_t(3 * f + 2), std::min(a, b), std::max(a, b));
    }
  };
  // Bucket by the lower vertex (a counting sort), then sort each bucket by (higher vertex, h)
  // packed in one integer: buckets are one vertex's edges, so short.
  count.assign(vertex_count + 1, 0);
  for_each_edge([&](uint32_t, uint32_t lo, uint32_t) { ++count[lo + 1]; });
  for (size_t k = 1; k <= vertex_count; ++k) count[k] += count[k - 1];
  keys.resize(n);
  for_each_edge([&](uint32_t h, uint32_t lo, uint32_t hi) { keys[count[lo]++] = uint64_t(hi) << 32 | h; });
  for (size_t k = 0, begin = 0; k < vertex_count; begin = count[k++]) {
    uint64_t* first = keys.data() + begin;
    uint64_t* last = keys.data() + count[k];
    if (last - first > 16) {
      std::sort(first, last);
    } else {
      for (uint64_t* i = first + 1; i < last; ++i) {  // insertion sort, the usual case
        const uint64_t x = *i;
        uint64_t* j = i;
        for (; j > first && x < *(j - 1); --j) *j = *(j - 1);
        *j = x;
      }
    }
  }
  order.resize(n);
  for (size_t k = 0, i = 0; k < vertex_count; ++k)
    for (; i < count[k]; ++i) {
      order[i] = uint32_t(keys[i]);
      keys[i] = uint64_t(k) << 32 | keys[i] >> 32;  // the edge (lo, hi)
    }
}

void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 std::vector<uint32_t>& order, std::vector<uint64_t>& keys, std::vector<uint32_t>& count) {
  sort_halfedges_by_edge(faces, vertex_count, order, keys, count);
  const size_t n = faces.size();
  twin.assign(n, -1);
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && keys[j] == keys[i]) ++j;
    if (j - i >= 2) {
      const uint32_t a = order[i], b = order[i + 1];  // the first two faces seen on this edge
      const bool opposite = faces[next_of(a)] == faces[prev_of(b)];
      if (rule == TwinRule::FirstTwoAnyWinding || opposite) {
        twin[a] = int32_t(b);
        twin[b] = int32_t(a);
      }
    }
    i = j;
  }
}

void check_tokenizer_input(const QuantizedMesh& mesh) {
  const size_t v = mesh.vertex_count();
  for (uint16_t c : mesh.coords)
    if (int(c) >= mesh.bins)
      throw MeshError("coordinate " + std::to_string(c) + " outside 0.." + std::to_string(mesh.bins - 1));
  if (mesh.faces.size() % 3) throw MeshError("face array size is not a multiple of 3");
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* t = &mesh.faces[3 * f];
    if (t[0] >= v || t[1] >= v || t[2] >= v)
      throw MeshError("face " + std::to_string(f) + " indexes a vertex out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw MeshError("face " + std::to_string(f) + " repeats a vertex (clean the mesh first)");
  }
}

}  // namespace edgebench::detail
