// glTF structure checks before assimp parses a .gltf/.glb: GLB chunk and (2.0) buffer sizes the
// file declares but does not hold (a 190-byte GLB whose JSON chunk claims 4 GB made assimp
// allocate for minutes), and node hierarchies deep or cyclic enough to exhaust the importer's
// recursion (a 600 KB glTF with a 20,000-level chain crashed it), in 1.0 and 2.0 files.
// Also extensions it would read as wrong geometry (check_extensions). Cost: one read of the JSON
// part, one pass over the nodes.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <vector>

#include "edgebench/core/json_number.h"
#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"
#include "gltf_document.h"
#include "load_checks.h"

namespace edgebench {
namespace fs = std::filesystem;
namespace {

constexpr size_t kMaxNodeDepth = 1000;

uint32_t le32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // glTF is little-endian, as is every machine the suite builds on
}

// The JSON chunk of a GLB and the length of its BIN chunk (0 when there is none).
std::string glb_json(const std::string& path, uint64_t size, uint64_t* bin_bytes, uint64_t* bin_offset) {
  std::ifstream in(path, std::ios::binary);
  char header[20];
  if (size < 20 || !in.read(header, 20)) throw MeshError("GLB shorter than its 20-byte header");
  if (std::memcmp(header, "glTF", 4) != 0) throw MeshError("GLB without the 'glTF' magic");
  const uint64_t version = le32(header + 4), total = le32(header + 8), json_bytes = le32(header + 12);
  if (total > size) throw MeshError("GLB header declares " + std::to_string(total) + " bytes but the file has " + std::to_string(size));
  if (version == 1) {  // glTF 1.0 binary: header, JSON, then the body (the "binary_glTF" buffer)
    if (20 + json_bytes > total)
      throw MeshError("GLB JSON part declares " + std::to_string(json_bytes) + " bytes but the file has " + std::to_string(size));
    *bin_bytes = total - 20 - json_bytes;
    *bin_offset = 20 + json_bytes;
    std::string json(json_bytes, '\0');
    in.read(json.data(), std::streamsize(json_bytes));
    return json;
  }
  if (std::memcmp(header + 16, "JSON", 4) != 0) throw MeshError("GLB whose first chunk is not JSON");
  if (20 + json_bytes > total)
    throw MeshError("GLB JSON chunk declares " + std::to_string(json_bytes) + " bytes but the file has " + std::to_string(size));
  std::string json(json_bytes, '\0');
  in.read(json.data(), std::streamsize(json_bytes));
  *bin_bytes = 0;
  char chunk[8];
  if (20 + json_bytes + 8 <= total && in.read(chunk, 8) && std::memcmp(chunk + 4, "BIN\0", 4) == 0) {
    *bin_bytes = le32(chunk);
    *bin_offset = 28 + json_bytes;
    if (28 + json_bytes + *bin_bytes > total)
      throw MeshError("GLB BIN chunk declares " + std::to_string(*bin_bytes) + " bytes but the file has " + std::to_string(size));
  }
  return json;
}

// Bytes a buffer's data really has: the BIN chunk, a data: URI's payload, or a file's size.
uint64_t available_bytes(const nlohmann::json& buffer, const fs::path& folder, uint64_t bin_bytes) {
  if (!buffer.contains("uri")) return bin_bytes;
  const std::string uri = buffer["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) {  // base64 holds 3 bytes per 4 characters; plain data at most its length
    const size_t comma = uri.find(','), payload = comma == std::string::npos ? 0 : uri.size() - comma - 1;
    return uri.find(";base64") < comma ? payload / 4 * 3 : payload;
  }
  std::error_code ec;
  const uint64_t size = fs::file_size(folder / uri, ec);
  return ec ? UINT64_MAX : size;  // a missing file is assimp's to report (or the confined IO's)
}

// glTF 2.0 only: 1.0 files (buffers keyed by name, KHR_binary_glTF's "binary_glTF" buffer)
// are left to assimp's own buffer checks.
void check_buffers(const nlohmann::json& gltf, const fs::path& folder, uint64_t bin_bytes) {
  if (!gltf.contains("buffers")) return;
  size_t i = 0;
  for (const auto& b : gltf.at("buffers")) {
    if (is_meshopt_fallback(b) && !b.contains("uri")) {  // need not hold data
      ++i;
      continue;
    }
    const uint64_t declared = b.contains("byteLength") ? json_number<uint64_t>(b["byteLength"], "buffer byteLength") : 0;
    const uint64_t has = available_bytes(b, folder, bin_bytes);
    if (declared > has)
      throw MeshError("buffer " + std::to_string(i) + " declares " + std::to_string(declared) + " bytes but its data has " +
                      std::to_string(has));
    ++i;
  }
}

// Depth of the node forest, without recursion; a node reached twice is a cycle or a shared
// child, which glTF forbids. Nodes are an array with index children (2.0) or an object with
// name children (1.0).
void check_nodes(const nlohmann::json& gltf) {
  if (!gltf.contains("nodes")) return;
  std::vector<const nlohmann::json*> nodes;
  std::unordered_map<std::string, size_t> by_name;
  for (const auto& [name, node] : gltf.at("nodes").items()) {
    by_name.emplace(name, nodes.size());
    nodes.push_back(&node);
  }
  const size_t n = nodes.size();
  auto children = [&](size_t node) {
    std::vector<size_t> out;
    if (!nodes[node]->is_object() || !nodes[node]->contains("children")) return out;
    for (const auto& c : nodes[node]->at("children")) {
      const auto named = c.is_string() ? by_name.find(c.get<std::string>()) : by_name.end();
      if (c.is_string() && named == by_name.end()) throw MeshError("a node names a child " + c.dump() + " that does not exist");
      out.push_back(c.is_string() ? named->second : json_number<size_t>(c, "a node's child"));
      if (out.back() >= n) throw MeshError("a node names child " + std::to_string(out.back()) + " of " + std::to_string(n) + " nodes");
    }
    return out;
  };
  std::vector<std::vector<size_t>> kids(n);  // resolved once: the JSON is read a single time
  std::vector<int> parents(n, 0);
  for (size_t node = 0; node < n; ++node)
    for (size_t child : kids[node] = children(node))
      if (++parents[child] > 1) throw MeshError("node " + std::to_string(child) + " has two parents (or is in a cycle)");
  std::vector<std::pair<size_t, size_t>> stack;  // node, depth
  size_t reached = 0;
  for (size_t root = 0; root < n; ++root)
    if (parents[root] == 0) stack.emplace_back(root, 1);
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    ++reached;
    if (depth > kMaxNodeDepth)
      throw MeshError("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels (the importer would overflow its stack)");
    for (size_t child : kids[node]) stack.emplace_back(child, depth + 1);
  }
  if (reached != n) throw MeshError("the node hierarchy has a cycle");
}

// Required extensions edgebench cannot read: refused by name before assimp sees the file,
// never turned into wrong triangles. Optional ones (in extensionsUsed only) have a fallback by
// the glTF rules and are ignored; gltf_plain.cpp converts the geometry ones assimp misreads.
void check_extensions(const nlohmann::json& gltf) {
  static const char* const kReadable[] = {
      "KHR_draco_mesh_compression", "KHR_mesh_quantization", "EXT_meshopt_compression", "KHR_meshopt_compression",
      "EXT_mesh_gpu_instancing",    "KHR_texture_transform", "KHR_lights_punctual",     "KHR_materials_variants",
      "EXT_texture_webp"};
  if (!gltf.contains("extensionsRequired") || !gltf["extensionsRequired"].is_array()) return;
  for (const auto& n : gltf["extensionsRequired"]) {
    const std::string name = n.is_string() ? n.get<std::string>() : n.dump();
    bool readable = name.rfind("KHR_materials_", 0) == 0;
    for (const char* ok : kReadable) readable = readable || name == ok;
    if (!readable) throw MeshError("uses " + name + ", not supported (a required glTF extension)");
  }
}

}  // namespace

std::optional<GltfFile> check_gltf_structure(const std::string& path, const std::string& ext) {
  if (ext != ".glb" && ext != ".gltf") return std::nullopt;
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  GltfFile file;
  std::string text;
  if (ext == ".gltf") {
    text = read_whole_file(path);
  } else {
    char magic[4] = {};
    std::ifstream(path, std::ios::binary).read(magic, 4);
    if (std::memcmp(magic, "glTF", 4) != 0) return std::nullopt;  // a text glTF named .glb: assimp decides
    text = glb_json(path, size, &file.bin_bytes, &file.bin_offset);
  }
  try {
    file.json = nlohmann::json::parse(text);
    const nlohmann::json& gltf = file.json;
    const nlohmann::json version = gltf.contains("asset") && gltf["asset"].is_object() ? gltf["asset"].value("version", nlohmann::json()) : nullptr;
    const bool version2 = version.is_string() && version.get<std::string>().rfind("2", 0) == 0;  // 1.0 files may give a number
    if (version2) check_extensions(gltf), check_buffers(gltf, fs::path(path).parent_path(), file.bin_bytes);
    check_nodes(gltf);
    if (!version2) return std::nullopt;
  } catch (const nlohmann::json::exception& e) {
    throw MeshError(std::string("malformed glTF JSON: ") + e.what());
  }
  return file;
}

namespace {

uint64_t saturating_add(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }
uint64_t saturating_mul(uint64_t a, uint64_t b) { return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b; }

uint64_t accessor_count(const nlohmann::json& gltf, const nlohmann::json& index) {
  const auto accessors = gltf.find("accessors");
  const size_t i = json_number<size_t>(index, "accessor index");
  if (accessors == gltf.end() || !accessors->is_array() || i >= accessors->size() || !(*accessors)[i].is_object()) return 0;
  return json_number_or<uint64_t>((*accessors)[i], "count", 0);
}

uint64_t mesh_triangles(const nlohmann::json& gltf, const nlohmann::json& mesh) {
  uint64_t total = 0;
  if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) return 0;
  for (const nlohmann::json& p : mesh["primitives"]) {
    if (!p.is_object()) continue;
    const int mode = json_number_or<int>(p, "mode", 4);
    uint64_t n = 0;
    if (p.contains("indices")) n = accessor_count(gltf, p["indices"]);
    else if (p.contains("attributes") && p["attributes"].is_object() && p["attributes"].contains("POSITION"))
      n = accessor_count(gltf, p["attributes"]["POSITION"]);
    total = saturating_add(total, mode == 4 ? n / 3 : (mode == 5 || mode == 6) && n >= 3 ? n - 2 : 0);
  }
  return total;
}

}  // namespace

uint64_t declared_triangles(const nlohmann::json& gltf) {
  const auto meshes = gltf.find("meshes");
  if (meshes == gltf.end() || !meshes->is_array()) return 0;
  std::vector<uint64_t> per_mesh;
  for (const nlohmann::json& m : *meshes) per_mesh.push_back(mesh_triangles(gltf, m));
  uint64_t total = 0;
  bool any_node = false;
  if (gltf.contains("nodes") && gltf["nodes"].is_array())
    for (const nlohmann::json& node : gltf["nodes"]) {
      if (!node.is_object() || !node.contains("mesh")) continue;
      const size_t m = json_number<size_t>(node["mesh"], "node mesh");
      if (m >= per_mesh.size()) continue;
      any_node = true;
      uint64_t instances = 1;
      if (node.contains("extensions") && node["extensions"].is_object() && node["extensions"].contains("EXT_mesh_gpu_instancing")) {
        const nlohmann::json& ext = node["extensions"]["EXT_mesh_gpu_instancing"];
        if (ext.is_object() && ext.contains("attributes") && ext["attributes"].is_object())
          for (const auto& [name, index] : ext["attributes"].items()) {
            instances = accessor_count(gltf, index);
            break;  // every attribute has the instance count
          }
      }
      total = saturating_add(total, saturating_mul(per_mesh[m], instances));
    }
  if (!any_node)
    for (uint64_t t : per_mesh) total = saturating_add(total, t);
  return total;
}

std::string read_glb_bin(const std::string& path, const GltfFile& file) {
  std::string bin(file.bin_bytes, '\0');
  std::ifstream in(path, std::ios::binary);
  if (file.bin_bytes && !(in.seekg(std::streamoff(file.bin_offset)) && in.read(bin.data(), std::streamsize(bin.size()))))
    throw MeshError("cannot read the GLB's BIN chunk");
  return bin;
}

}  // namespace edgebench
