// p' = (p - center) * scale: the map SPEC 1's normalization applies, and the maps the metric
// presets put meshes into their scoring frames with.
#pragma once
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

// scale > 0.
struct Similarity {
  double center[3] = {0, 0, 0};
  double scale = 1;
  // This map, then `next`.
  Similarity then(const Similarity& next) const;
  Similarity inverse() const;
};

// The box of a mesh's positions, and the map that centres it with longest side 2 * half (a mesh
// of zero extent, or none, is only centred). Cost: one pass over the positions.
void bounding_box(const Mesh& m, double lo[3], double hi[3]);
Similarity box_map(const Mesh& m, double half);
// Positions (or an n x 6 cloud's xyz, stride 6) through `map`, in double, stored as float.
void apply_map(const Similarity& map, std::vector<float>& xyz, size_t stride);

}  // namespace edgebench
