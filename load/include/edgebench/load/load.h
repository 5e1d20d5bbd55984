// Loading meshes through assimp: every format it reads (GLB/glTF, OBJ, PLY, STL, OFF, FBX, DAE,
// 3DS, AC, B3D, ASE, ...). The node hierarchy is flattened with each node's transform applied,
// polygons are triangulated, points and lines are dropped.
#pragma once
#include <string>
#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

struct LoadOptions {
  bool keep_attributes = true;  // normals, UVs, vertex colours, materials
  // > 0: a glTF whose JSON declares more triangles than this (declared_triangles: instances
  // included) is refused before any buffer, texture or assimp import is touched.
  uint64_t max_declared_faces = 0;
};

// Loads every triangle of the scene in `path`. Vertices are not welded (see weld_positions).
// Throws MeshError("<path>: <reason>") for a missing, unreadable or unsupported file, or a scene
// without triangles. Cost: one assimp import plus O(V + F) copying.
Mesh load_mesh(const std::string& path, const LoadOptions& options = {});

// A MeshError's message without its leading "<path>: " (for logs that name the file anyway).
std::string reason_without_path(const std::string& message, const std::string& path);

// True when assimp has an importer for the file's extension.
bool is_supported_mesh_file(const std::string& path);

// What a folder scan picks up: supported extensions except generic ones (.xml, which assimp
// claims for Ogre and Irrlicht scenes but which game folders use for configuration).
bool is_mesh_file_for_scan(const std::string& path);

}  // namespace edgebench
