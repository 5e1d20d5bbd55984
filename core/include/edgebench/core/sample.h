// Area-uniform surface samples with face normals.
#pragma once
#include <cstdint>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

// n samples as n x 6 floats (x, y, z, nx, ny, nz), normals of the sampled face (unit length,
// zero for a zero-area face, which is never sampled unless all faces have zero area).
// Deterministic for a given seed. Cost: O(F + n log F).
std::vector<float> sample_surface(const Mesh& mesh, size_t n, uint64_t seed);

}  // namespace edgebench
