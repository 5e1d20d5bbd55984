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

// Binary PLY in memory: float positions (and normals), or uint16 bins for a quantized mesh.
std::string ply_bytes(const Mesh& mesh);
std::string ply_bytes(const QuantizedMesh& mesh);

// Reads back exactly the layout ply_bytes(QuantizedMesh) writes (uint16 bins, int indices);
// throws MeshError for anything else. `bins` is not stored in the file.
QuantizedMesh parse_quantized_ply(const std::string& bytes, int bins);

}  // namespace edgebench
