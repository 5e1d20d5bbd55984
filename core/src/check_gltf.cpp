// glTF 2.0 structure checks before assimp parses a .gltf/.glb: sizes the file declares but does
// not hold (a 190-byte GLB whose JSON chunk claims 4 GB made assimp allocate for minutes) and
// node hierarchies deep or cyclic enough to exhaust the importer's recursion (a 600 KB glTF
// with a 20,000-level chain crashed it). Cost: one read of the JSON part, one pass over nodes.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "edgebench/core/mesh.h"
#include "edgebench/core/text_file.h"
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
std::string glb_json(const std::string& path, uint64_t size, uint64_t* bin_bytes) {
  std::ifstream in(path, std::ios::binary);
  char header[20];
  if (size < 20 || !in.read(header, 20)) throw MeshError("GLB shorter than its 20-byte header");
  if (std::memcmp(header, "glTF", 4) != 0) throw MeshError("GLB without the 'glTF' magic");
  const uint64_t total = le32(header + 8), json_bytes = le32(header + 12);
  if (total > size) throw MeshError("GLB header declares " + std::to_string(total) + " bytes but the file has " + std::to_string(size));
  if (std::memcmp(header + 16, "JSON", 4) != 0) throw MeshError("GLB whose first chunk is not JSON");
  if (20 + json_bytes > total)
    throw MeshError("GLB JSON chunk declares " + std::to_string(json_bytes) + " bytes but the file has " + std::to_string(size));
  std::string json(json_bytes, '\0');
  in.read(json.data(), std::streamsize(json_bytes));
  *bin_bytes = 0;
  char chunk[8];
  if (20 + json_bytes + 8 <= total && in.read(chunk, 8) && std::memcmp(chunk + 4, "BIN\0", 4) == 0) {
    *bin_bytes = le32(chunk);
    if (28 + json_bytes + *bin_bytes > total)
      throw MeshError("GLB BIN chunk declares " + std::to_string(*bin_bytes) + " bytes but the file has " + std::to_string(size));
  }
  return json;
}

// Bytes a buffer's data really has: the BIN chunk, a data: URI's payload, or a file's size.
uint64_t available_bytes(const nlohmann::json& buffer, const fs::path& folder, uint64_t bin_bytes) {
  if (!buffer.contains("uri")) return bin_bytes;
  const std::string uri = buffer["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) return (uri.size() - std::min(uri.size(), uri.find(',') + 1)) / 4 * 3;
  std::error_code ec;
  const uint64_t size = fs::file_size(folder / uri, ec);
  return ec ? UINT64_MAX : size;  // a missing file is assimp's to report (or the confined IO's)
}

void check_buffers(const nlohmann::json& gltf, const fs::path& folder, uint64_t bin_bytes) {
  if (!gltf.contains("buffers")) return;
  size_t i = 0;
  for (const auto& b : gltf.at("buffers")) {
    const uint64_t declared = b.value("byteLength", uint64_t(0)), has = available_bytes(b, folder, bin_bytes);
    if (declared > has)
      throw MeshError("buffer " + std::to_string(i) + " declares " + std::to_string(declared) + " bytes but its data has " +
                      std::to_string(has));
    ++i;
  }
}

// Depth of the node forest, without recursion; a node reached twice is a cycle or a shared
// child, which glTF forbids.
void check_nodes(const nlohmann::json& gltf) {
  if (!gltf.contains("nodes")) return;
  const auto& nodes = gltf.at("nodes");
  const size_t n = nodes.size();
  std::vector<int> parents(n, 0);
  for (const auto& node : nodes)
    for (const auto& c : node.value("children", nlohmann::json::array())) {
      const size_t child = c.get<size_t>();
      if (child >= n) throw MeshError("a node names child " + std::to_string(child) + " of " + std::to_string(n) + " nodes");
      if (++parents[child] > 1) throw MeshError("node " + std::to_string(child) + " has two parents (or is in a cycle)");
    }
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
    for (const auto& c : nodes[node].value("children", nlohmann::json::array())) stack.emplace_back(c.get<size_t>(), depth + 1);
  }
  if (reached != n) throw MeshError("the node hierarchy has a cycle");
}

}  // namespace

void check_gltf_structure(const std::string& path, const std::string& ext) {
  if (ext != ".glb" && ext != ".gltf") return;
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  uint64_t bin_bytes = 0;
  std::string text;
  if (ext == ".gltf") {
    text = read_whole_file(path);
  } else {
    char magic[4] = {};
    std::ifstream(path, std::ios::binary).read(magic, 4);
    if (std::memcmp(magic, "glTF", 4) != 0) return;  // a text glTF named .glb: assimp decides
    text = glb_json(path, size, &bin_bytes);
  }
  nlohmann::json gltf;
  try {
    gltf = nlohmann::json::parse(text);
    check_buffers(gltf, fs::path(path).parent_path(), bin_bytes);
    check_nodes(gltf);
  } catch (const nlohmann::json::exception& e) {
    throw MeshError(std::string("malformed glTF JSON: ") + e.what());
  }
}

}  // namespace edgebench
