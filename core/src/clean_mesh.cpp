// Welding and removal of degenerate, duplicate and unreferenced elements.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <unordered_set>

#include "edgebench/core/clean.h"

namespace edgebench {
namespace {

struct FaceKeyHash {
  size_t operator()(const std::array<uint32_t, 3>& k) const {
    uint64_t h = (uint64_t(k[0]) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(k[1]) * 0xC2B2AE3D27D4EB4Full) ^
                 (uint64_t(k[2]) * 0x165667B19E3779F9ull);
    return size_t(h ^ (h >> 29));
  }
};

// Copies the kept rows (remap[i] != -1) of a per-vertex array with `stride` values.
template <typename T>
void compact_rows(std::vector<T>& values, size_t stride, const std::vector<int64_t>& remap) {
  if (values.empty()) return;
  for (size_t i = 0; i < remap.size(); ++i) {
    if (remap[i] < 0 || size_t(remap[i]) == i) continue;
    std::copy_n(&values[i * stride], stride, &values[size_t(remap[i]) * stride]);
  }
  values.resize(size_t(std::count_if(remap.begin(), remap.end(), [](int64_t r) { return r >= 0; })) * stride);
}

// Shared by Mesh and QuantizedMesh: only faces and a vertex count are needed to decide.
// `per_face` (may be empty) is compacted alongside the faces.
// Returns the vertex remap (old -> new, -1 when removed).
std::vector<int64_t> drop_bad_faces(std::vector<uint32_t>& faces, std::vector<uint32_t>& per_face,
                                    size_t vertex_count, CleanReport& report) {
  std::unordered_set<std::array<uint32_t, 3>, FaceKeyHash> seen;
  seen.reserve(faces.size() / 3 * 2);
  size_t out = 0;
  for (size_t i = 0; i + 2 < faces.size(); i += 3) {
    uint32_t a = faces[i], b = faces[i + 1], c = faces[i + 2];
    if (a == b || b == c || a == c) { ++report.degenerate_faces; continue; }
    std::array<uint32_t, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) { ++report.duplicate_faces; continue; }
    if (!per_face.empty()) per_face[out / 3] = per_face[i / 3];
    faces[out] = a, faces[out + 1] = b, faces[out + 2] = c;
    out += 3;
  }
  faces.resize(out);
  if (!per_face.empty()) per_face.resize(out / 3);
  std::vector<int64_t> remap(vertex_count, -1);
  for (uint32_t v : faces) remap[v] = 0;
  int64_t next = 0;
  for (auto& r : remap) r = r == 0 ? next++ : -1;
  report.unreferenced_vertices += vertex_count - size_t(next);
  for (auto& v : faces) v = uint32_t(remap[v]);
  return remap;
}

}  // namespace

size_t weld_positions(Mesh& mesh) {
  const size_t n = mesh.vertex_count();
  auto bits = [&](size_t i) {
    std::array<uint32_t, 3> k;
    for (int a = 0; a < 3; ++a) {
      float x = mesh.positions[3 * i + a];
      if (x == 0.0f) x = 0.0f;  // -0 welds with +0
      k[a] = std::bit_cast<uint32_t>(x);
    }
    return k;
  };
  std::unordered_map<std::array<uint32_t, 3>, uint32_t, FaceKeyHash> first;
  first.reserve(n * 2);
  std::vector<int64_t> remap(n);
  std::vector<uint32_t> target(n);
  uint32_t next = 0;
  for (size_t i = 0; i < n; ++i) {
    auto [it, inserted] = first.try_emplace(bits(i), next);
    target[i] = it->second;
    remap[i] = inserted ? int64_t(next++) : -1;
  }
  for (auto& v : mesh.faces) v = target[v];
  compact_rows(mesh.positions, 3, remap);
  compact_rows(mesh.normals, 3, remap);
  compact_rows(mesh.uvs, 2, remap);
  compact_rows(mesh.colors, 4, remap);
  return n - next;
}

CleanReport remove_bad_elements(Mesh& mesh) {
  CleanReport report;
  auto remap = drop_bad_faces(mesh.faces, mesh.face_material, mesh.vertex_count(), report);
  compact_rows(mesh.positions, 3, remap);
  compact_rows(mesh.normals, 3, remap);
  compact_rows(mesh.uvs, 2, remap);
  compact_rows(mesh.colors, 4, remap);
  return report;
}

CleanReport remove_bad_elements(QuantizedMesh& mesh) {
  CleanReport report;
  std::vector<uint32_t> no_per_face;
  auto remap = drop_bad_faces(mesh.faces, no_per_face, mesh.vertex_count(), report);
  compact_rows(mesh.coords, 3, remap);
  return report;
}

CleanReport clean_mesh(Mesh& mesh) {
  size_t welded = weld_positions(mesh);
  CleanReport report = remove_bad_elements(mesh);
  report.welded_vertices = welded;
  return report;
}

size_t count_zero_area_faces(const QuantizedMesh& m) {
  size_t n = 0;
  for (size_t i = 0; i + 2 < m.faces.size(); i += 3)
    n += collinear(&m.coords[3 * size_t(m.faces[i])], &m.coords[3 * size_t(m.faces[i + 1])], &m.coords[3 * size_t(m.faces[i + 2])]);
  return n;
}

void validate_mesh(const Mesh& mesh) {
  if (mesh.positions.size() % 3 || mesh.faces.size() % 3) throw MeshError("array sizes are not multiples of 3");
  for (float x : mesh.positions)
    if (!std::isfinite(x)) throw MeshError("a vertex coordinate is NaN or infinite");
  const size_t n = mesh.vertex_count();
  for (uint32_t v : mesh.faces)
    if (v >= n) throw MeshError("face index " + std::to_string(v) + " out of range (" + std::to_string(n) + " vertices)");
}

}  // namespace edgebench
