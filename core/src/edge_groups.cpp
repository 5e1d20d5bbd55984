// Half-edges grouped by undirected edge (edge_groups.h).
#include "edgebench/core/edge_groups.h"

#include <algorithm>

namespace edgebench {

void edge_groups(std::span<const uint32_t> faces, size_t vertex_count, EdgeGroups& groups) {
  const size_t n = faces.size() - faces.size() % 3;
  auto for_each_halfedge = [&](auto&& fn) {
    for (size_t f = 0; 3 * f < n; ++f) {
      const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
      fn(uint32_t(3 * f), std::min(b, c), std::max(b, c));
      fn(uint32_t(3 * f + 1), std::min(c, a), std::max(c, a));
      fn(uint32_t(3 * f + 2), std::min(a, b), std::max(a, b));
    }
  };
  // Bucket by the lower vertex (a counting sort), then sort each bucket by (higher vertex, h)
  // packed in one integer: a bucket holds one vertex's edges to higher vertices, so it is short.
  std::vector<uint32_t>& count = groups.scratch;
  std::vector<uint64_t>& keys = groups.edge;
  count.assign(vertex_count + 1, 0);
  for_each_halfedge([&](uint32_t, uint32_t lo, uint32_t) { ++count[lo + 1]; });
  for (size_t k = 1; k <= vertex_count; ++k) count[k] += count[k - 1];
  keys.resize(n);
  for_each_halfedge([&](uint32_t h, uint32_t lo, uint32_t hi) { keys[count[lo]++] = uint64_t(hi) << 32 | h; });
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
  groups.halfedges.resize(n);
  for (size_t k = 0, i = 0; k < vertex_count; ++k)
    for (; i < count[k]; ++i) {
      groups.halfedges[i] = uint32_t(keys[i]);
      keys[i] = uint64_t(k) << 32 | keys[i] >> 32;  // the edge (lower, higher)
    }
}

}  // namespace edgebench
