// Checks of a file's declared structure before assimp reads it (load_assimp.cpp): hostile
// sizes and depths are refused with a MeshError instead of reaching the importer.
#pragma once
#include <string>

namespace edgebench {

// .gltf/.glb (`ext` lower-case): GLB chunk sizes and buffer byteLengths against the bytes the
// file really has, node hierarchy depth (at most 1000) and shape (a forest: no cycles, no
// shared children). Other extensions: no-op.
void check_gltf_structure(const std::string& path, const std::string& ext);

}  // namespace edgebench
