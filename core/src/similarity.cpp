#include "edgebench/core/similarity.h"

#include <algorithm>
#include <limits>

namespace edgebench {

Similarity Similarity::then(const Similarity& next) const {
  // ((p - c1) s1 - c2) s2 = (p - (c1 + c2 / s1)) s1 s2
  Similarity out;
  for (int k = 0; k < 3; ++k) out.center[k] = center[k] + next.center[k] / scale;
  out.scale = scale * next.scale;
  return out;
}

Similarity Similarity::inverse() const {
  // p = q / s + c = (q - (-c s)) (1 / s)
  Similarity out;
  for (int k = 0; k < 3; ++k) out.center[k] = -center[k] * scale;
  out.scale = 1 / scale;
  return out;
}

void bounding_box(const Mesh& m, double lo[3], double hi[3]) {
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::max(), hi[k] = -lo[k];
  for (size_t i = 0; i < m.positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], double(m.positions[i]));
    hi[i % 3] = std::max(hi[i % 3], double(m.positions[i]));
  }
}

Similarity box_map(const Mesh& m, double half) {
  double lo[3], hi[3], extent = 0;
  bounding_box(m, lo, hi);
  Similarity out;
  for (int k = 0; k < 3; ++k) out.center[k] = (lo[k] + hi[k]) / 2, extent = std::max(extent, hi[k] - lo[k]);
  out.scale = extent > 0 ? 2 * half / extent : 1;
  return out;
}

void apply_map(const Similarity& map, std::vector<float>& xyz, size_t stride) {
  for (size_t i = 0; i + 2 < xyz.size(); i += stride)
    for (int k = 0; k < 3; ++k) xyz[i + k] = float((double(xyz[i + k]) - map.center[k]) * map.scale);
}

}  // namespace edgebench
