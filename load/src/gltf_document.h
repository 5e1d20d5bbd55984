// A glTF 2.0 file as JSON plus the bytes of each buffer, for the passes that turn what assimp
// would misread (quantized, meshopt-compressed, instanced, skinned, texture-transformed files)
// into plain glTF before it parses the file (gltf_plain.cpp). Internal to load.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace edgebench {

struct GltfDocument {
  nlohmann::json json;
  std::vector<std::string> buffers;  // bytes of buffer i; empty for a meshopt fallback buffer
  std::vector<std::string> notes;    // what was converted or ignored, for the sample's metadata
};

// A buffer that EXT_meshopt_compression (or KHR_) marks as the fallback of compressed views:
// it need not hold data.
bool is_meshopt_fallback(const nlohmann::json& buffer);

// Reads the buffers `json` names: the GLB's BIN chunk (`bin`), data: URIs, or files beside
// `path` (inside its folder only). Throws MeshError for a missing or escaping buffer file.
GltfDocument read_gltf_buffers(nlohmann::json json, const std::string& path, std::string bin);

// Decodes every EXT_meshopt_compression buffer view with libmeshoptimizer (filters included):
// afterwards every view holds plain bytes. Throws MeshError naming the view when one does not
// decode. Cost: one decode per compressed view.
void decode_meshopt_views(GltfDocument& doc);

// Accessor `index` as floats, `count * components` of them: integer components converted as
// glTF says (normalized: c / (2^n - 1), at least -1 for signed; otherwise the integer value),
// byteStride and sparse substitution applied. Throws MeshError for data outside its buffer.
std::vector<float> read_accessor(const GltfDocument& doc, size_t index);

// Components per element of an accessor type ("VEC3": 3, "MAT4": 16).
int accessor_components(const std::string& type);

// Appends a FLOAT accessor of `type` holding `values` (tightly packed, min/max filled for
// POSITION's sake) and returns its index.
size_t add_float_accessor(GltfDocument& doc, const std::vector<float>& values, const std::string& type);

// The document as one GLB: every buffer concatenated into the BIN chunk (each 8-byte aligned),
// the views re-pointed, no external buffer left. Images keep their URIs.
std::string write_glb(const GltfDocument& doc);

}  // namespace edgebench
