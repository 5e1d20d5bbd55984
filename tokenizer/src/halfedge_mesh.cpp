#include "halfedge_mesh.h"

#include <algorithm>
#include <string>

namespace edgebench::detail {

void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 EdgeGroups& edges) {
  edge_groups(faces, vertex_count, edges);
  twin.assign(edges.halfedges.size(), -1);
  for_each_edge_group(edges, [&](size_t first, size_t count) {
    if (count < 2) return;
    const uint32_t a = edges.halfedges[first], b = edges.halfedges[first + 1];  // the first two faces seen on this edge
    const bool opposite = faces[next_of(a)] == faces[prev_of(b)];
    if (rule == TwinRule::FirstTwoAnyWinding || opposite) {
      twin[a] = int32_t(b);
      twin[b] = int32_t(a);
    }
  });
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
