// Checks of a file's declared structure before assimp reads it (load_assimp.cpp): hostile
// sizes and depths are refused with a MeshError instead of reaching the importer; glTF that
// assimp would misread is converted to plain glTF first (gltf_plain.cpp).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace edgebench {

// A glTF 2.0 file's JSON and where its GLB BIN chunk lies (bin_bytes 0: none, or a .gltf).
struct GltfFile {
  nlohmann::json json;
  uint64_t bin_offset = 0, bin_bytes = 0;
};

// .gltf/.glb (`ext` lower-case): GLB chunk sizes and buffer byteLengths against the bytes the
// file really has, node hierarchy depth (at most 1000) and shape (a forest: no cycles, no
// shared children), required extensions edgebench cannot read (refused by name). Returns the
// parsed file for glTF 2.0; nothing for 1.0 files and other extensions.
std::optional<GltfFile> check_gltf_structure(const std::string& path, const std::string& ext);

// The triangles a glTF 2.0 file's JSON declares for what load_mesh reads: every node's mesh,
// times its EXT_mesh_gpu_instancing count; a triangle-list primitive count/3 of its indices (or
// of POSITION without indices), a strip or fan count - 2, points and lines none; the meshes
// once each when no node names one. Saturates at UINT64_MAX. What prep's max_input_faces
// compares before anything is decoded. Cost: one walk over the JSON.
uint64_t declared_triangles(const nlohmann::json& gltf);

// The BIN chunk of a GLB (empty for a .gltf). Cost: one read of that chunk.
std::string read_glb_bin(const std::string& path, const GltfFile& file);

// A file assimp can read as it is gives nothing; one that uses what it would misread (see
// gltf_plain.cpp) gives the equivalent plain GLB and notes on what was converted.
struct PlainGltf {
  std::string glb;
  std::vector<std::string> notes;
};
std::optional<PlainGltf> plain_gltf(const std::string& path, const GltfFile& file);

// Notes on extensions read without effect on geometry (shading-only KHR_materials_*, ...).
std::vector<std::string> gltf_notes(const nlohmann::json& gltf);

}  // namespace edgebench
