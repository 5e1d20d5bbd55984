// Cleaning steps, each O(V + F) expected time with hashing, in place.
#pragma once
#include <cstddef>
#include <cstdint>

#include "edgebench/core/mesh.h"

namespace edgebench {

struct CleanReport {
  size_t welded_vertices = 0;       // vertices merged into an earlier one at the same position
  size_t degenerate_faces = 0;      // faces with a repeated vertex
  size_t duplicate_faces = 0;       // faces with the vertex set of an earlier face (any winding)
  size_t unreferenced_vertices = 0;
};

// Merges vertices with bit-identical positions (+0 and -0 are equal); the first vertex keeps its
// attributes. Faces are remapped, nothing is removed.
size_t weld_positions(Mesh& mesh);

// Removes faces with a repeated vertex index, then faces whose vertex set equals an earlier
// face's (first occurrence wins), then unreferenced vertices. Face order is kept.
CleanReport remove_bad_elements(Mesh& mesh);
CleanReport remove_bad_elements(QuantizedMesh& mesh);

// weld_positions followed by remove_bad_elements.
CleanReport clean_mesh(Mesh& mesh);

// Exact test for integer coordinates: the three points are collinear (the triangle has no area).
template <typename T>
bool collinear(const T* a, const T* b, const T* c) {
  const int64_t u[3] = {int64_t(b[0]) - a[0], int64_t(b[1]) - a[1], int64_t(b[2]) - a[2]};
  const int64_t v[3] = {int64_t(c[0]) - a[0], int64_t(c[1]) - a[1], int64_t(c[2]) - a[2]};
  return u[1] * v[2] == u[2] * v[1] && u[2] * v[0] == u[0] * v[2] && u[0] * v[1] == u[1] * v[0];
}

// Faces of a quantized mesh whose corners are collinear.
size_t count_zero_area_faces(const QuantizedMesh& mesh);

// Throws MeshError when a face index is out of range or a position is NaN or infinite.
void validate_mesh(const Mesh& mesh);

}  // namespace edgebench
