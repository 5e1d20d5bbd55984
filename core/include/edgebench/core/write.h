// Writing meshes: OBJ (text) and PLY (binary little-endian). Positions, faces, and per-vertex
// normals where present.
#pragma once
#include <string>

#include "edgebench/core/mesh.h"

namespace edgebench {

// Writes by extension (.obj or .ply). Throws MeshError naming the file on failure.
void write_mesh(const std::string& path, const Mesh& mesh);
void write_obj(const std::string& path, const Mesh& mesh);
void write_ply(const std::string& path, const Mesh& mesh);

}  // namespace edgebench
