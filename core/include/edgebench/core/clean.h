// Cleaning steps, each O(V + F) expected time with hashing, in place.
#pragma once
#include <cstddef>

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

// Throws MeshError when a face index is out of range or a position is NaN or infinite.
void validate_mesh(const Mesh& mesh);

}  // namespace edgebench
