#include "halfedge_mesh.h"

#include <algorithm>
#include <string>

namespace edgebench::detail {

void sort_halfedges_by_edge(std::span<const uint32_t> faces, size_t vertex_count, std::vector<uint32_t>& order,
                            std::vector<uint32_t>& tmp, std::vector<uint32_t>& count) {
  auto lo = [&](uint32_t h) { return std::min(faces[next_of(h)], faces[prev_of(h)]); };
  auto hi = [&](uint32_t h) { return std::max(faces[next_of(h)], faces[prev_of(h)]); };
  order.resize(faces.size());
  for (uint32_t h = 0; h < order.size(); ++h) order[h] = h;
  counting_sort(order, tmp, count, vertex_count, hi);
  counting_sort(tmp, order, count, vertex_count, lo);
}

void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 std::vector<uint32_t>& order, std::vector<uint32_t>& tmp, std::vector<uint32_t>& count) {
  sort_halfedges_by_edge(faces, vertex_count, order, tmp, count);
  const size_t n = faces.size();
  twin.assign(n, -1);
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && same_edge(faces, order[i], order[j])) ++j;
    if (j - i >= 2) {
      const uint32_t a = order[i], b = order[i + 1];  // the first two faces seen on this edge
      const bool opposite = faces[next_of(a)] == faces[prev_of(b)];
      if (rule == TwinRule::FirstTwoAnyWinding || opposite) {
        twin[a] = int32_t(b);
        twin[b] = int32_t(a);
      }
    }
    i = j;
  }
}

void check_tokenizer_input(const QuantizedMesh& mesh) {
  const size_t v = mesh.vertex_count();
  for (uint16_t c : mesh.coords)
    if (int(c) >= mesh.bins)
      throw MeshError("coordinate " + std::to_string(c) + " outside 0.." + std::to_string(mesh.bins - 1));
  if (mesh.faces.size() % 3) throw MeshError("face array size is not a multiple of 3");
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* t = &mesh.faces[3 * f];
    if (t[0] >= v || t[1] >= v || t[2] >= v)
      throw MeshError("face " + std::to_string(f) + " indexes a vertex out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw MeshError("face " + std::to_string(f) + " repeats a vertex (clean the mesh first)");
  }
}

}  // namespace edgebench::detail
