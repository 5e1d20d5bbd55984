// Topology by vertex index (topology.h).
#include "edgebench/core/topology.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include "edgebench/core/edge_groups.h"
#include "edgebench/core/face_normals.h"

namespace edgebench {
namespace {

uint32_t find(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// The mesh's edges between two different vertices (edge_groups without the half-edges of faces
// that repeat a vertex), with what the counts below read of each half-edge.
struct Edges {
  EdgeGroups groups;
  const Mesh& m;
  explicit Edges(const Mesh& mesh) : m(mesh) {
    edge_groups(m.faces, m.vertex_count(), groups);
    size_t kept = 0;
    for (size_t i = 0; i < groups.edge.size(); ++i)
      if (edge_lower(groups.edge[i]) != edge_higher(groups.edge[i]))
        groups.halfedges[kept] = groups.halfedges[i], groups.edge[kept++] = groups.edge[i];
    groups.halfedges.resize(kept), groups.edge.resize(kept);
  }
  uint32_t face(size_t i) const { return groups.halfedges[i] / 3; }
  uint32_t lo(size_t i) const { return edge_lower(groups.edge[i]); }
  uint32_t hi(size_t i) const { return edge_higher(groups.edge[i]); }
  // The half-edge runs lo -> hi (its start, the corner after the one it faces, is lo).
  bool forward(size_t i) const {
    const uint32_t h = groups.halfedges[i];
    return m.faces[h - h % 3 + (h % 3 + 1) % 3] == lo(i);
  }
  template <class Visit>
  void for_each(Visit visit) const { for_each_edge_group(groups, visit); }
};

}  // namespace

bool is_zero_area_face(const Mesh& m, size_t f) {
  double n[3];
  face_cross(m.positions.data(), &m.faces[3 * f], n);
  return n[0] == 0 && n[1] == 0 && n[2] == 0;
}

namespace {

// Vertices whose incident faces split into more than one fan (faces joined across edges at that vertex).
size_t count_non_manifold_vertices(const Mesh& m, const Edges& edges) {
  const size_t F = m.face_count();
  std::vector<uint32_t> corner_parent(3 * F);  // corner (f, k): union corners sharing an edge at one vertex
  std::iota(corner_parent.begin(), corner_parent.end(), 0u);
  auto corner = [&](uint32_t f, uint32_t v) {
    for (uint32_t k = 0; k < 3; ++k)
      if (m.faces[3 * f + k] == v) return 3 * f + k;
    return 3 * f;
  };
  edges.for_each([&](size_t i, size_t n) {
    if (n != 2) return;  // a manifold edge joins the fans of both its vertices
    for (uint32_t v : {edges.lo(i), edges.hi(i)}) {
      const uint32_t a = find(corner_parent, corner(edges.face(i), v)), b = find(corner_parent, corner(edges.face(i + 1), v));
      corner_parent[a] = b;
    }
  });
  std::vector<uint32_t> fans(m.vertex_count(), 0);
  for (uint32_t c = 0; c < 3 * F; ++c)
    if (find(corner_parent, c) == c) ++fans[m.faces[c]];
  return size_t(std::count_if(fans.begin(), fans.end(), [](uint32_t n) { return n > 1; }));
}

size_t count_degenerate_faces(const Mesh& m) {
  size_t n = 0;
  for (size_t f = 0; f < m.face_count(); ++f) {
    const uint32_t* t = &m.faces[3 * f];
    n += t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || is_zero_area_face(m, f);
  }
  return n;
}

// Patches: faces joined across interior manifold edges their two faces run oppositely.
void label_patches(const Edges& edges, size_t faces, MeshComponents& c) {
  std::vector<uint32_t> parent(faces);
  std::iota(parent.begin(), parent.end(), 0u);
  edges.for_each([&](size_t i, size_t n) {
    if (n == 2 && edges.forward(i) != edges.forward(i + 1)) parent[find(parent, edges.face(i + 1))] = find(parent, edges.face(i));
  });
  std::vector<uint32_t> label(faces, UINT32_MAX);
  c.face_patch.assign(faces, 0);
  c.patches = 0;
  for (uint32_t f = 0; f < faces; ++f) {
    uint32_t& l = label[find(parent, f)];
    if (l == UINT32_MAX) l = uint32_t(c.patches++);
    c.face_patch[f] = l;
  }
}

// Components through shared edges, numbered in order of their first face.
void label_components(const Edges& edges, size_t faces, MeshComponents& c) {
  std::vector<uint32_t> parent(faces);
  std::iota(parent.begin(), parent.end(), 0u);
  edges.for_each([&](size_t i, size_t n) {
    for (size_t k = 1; k < n; ++k) parent[find(parent, edges.face(i + k))] = find(parent, edges.face(i));
  });
  std::vector<uint32_t> label(faces, UINT32_MAX);
  c.face_component.assign(faces, 0);
  c.components.clear();
  for (uint32_t f = 0; f < faces; ++f) {
    uint32_t& l = label[find(parent, f)];
    if (l == UINT32_MAX) l = uint32_t(c.components.size()), c.components.emplace_back();
    c.face_component[f] = l;
    ++c.components[l].faces;
  }
}

double face_signed_volume(const Mesh& m, size_t f) {
  const float* p[3];
  for (int k = 0; k < 3; ++k) p[k] = &m.positions[3 * size_t(m.faces[3 * f + k])];
  // det(p0, p1, p2) / 6: the signed tetrahedron with the origin
  return (double(p[0][0]) * (double(p[1][1]) * p[2][2] - double(p[1][2]) * p[2][1]) -
          double(p[0][1]) * (double(p[1][0]) * p[2][2] - double(p[1][2]) * p[2][0]) +
          double(p[0][2]) * (double(p[1][0]) * p[2][1] - double(p[1][1]) * p[2][0])) / 6;
}

}  // namespace

MeshQuality mesh_quality(const Mesh& m, MeshComponents* components) {
  MeshQuality q;
  q.faces = m.face_count();
  q.vertices = m.vertex_count();
  q.degenerate_faces = count_degenerate_faces(m);
  const Edges edges(m);
  MeshComponents local;
  MeshComponents& c = components ? *components : local;
  label_components(edges, q.faces, c);
  if (components) label_patches(edges, q.faces, c);
  std::vector<uint32_t> rim(m.vertex_count());  // vertices joined by boundary edges
  std::iota(rim.begin(), rim.end(), 0u);
  std::vector<uint8_t> on_rim(m.vertex_count(), 0);
  size_t interior = 0, consistent = 0;
  edges.for_each([&](size_t i, size_t n) {
    ComponentSummary& owner = c.components[c.face_component[edges.face(i)]];
    if (n != 2) owner.closed = false;
    if (n == 1) {
      ++q.boundary_edges;
      rim[find(rim, edges.lo(i))] = find(rim, edges.hi(i));
      on_rim[edges.lo(i)] = on_rim[edges.hi(i)] = 1;
    }
    if (n >= 3) ++q.non_manifold_edges, ++owner.non_manifold_edges;
    if (n == 2) {
      ++interior;
      const bool opposite = edges.forward(i) != edges.forward(i + 1);
      consistent += opposite;
      owner.inconsistent_edges += !opposite;
    }
  });
  for (uint32_t v = 0; v < m.vertex_count(); ++v) q.boundary_loops += on_rim[v] && find(rim, v) == v;
  for (size_t f = 0; f < q.faces; ++f) {
    const double v = face_signed_volume(m, f);
    q.signed_volume += v;
    c.components[c.face_component[f]].signed_volume += v;
  }
  q.components = c.components.size();
  for (const ComponentSummary& s : c.components) {
    q.closed_components += s.closed;
    q.outward_closed_components += s.closed && s.signed_volume > 0;
    q.inconsistent_manifold_components += s.non_manifold_edges == 0 && s.inconsistent_edges > 0;
  }
  q.inconsistent_edges = interior - consistent;
  q.non_manifold_vertices = count_non_manifold_vertices(m, edges);
  q.watertight = q.faces > 0 && q.boundary_edges == 0 && q.non_manifold_edges == 0;
  if (interior > 0) q.orientation_consistency = double(consistent) / double(interior);
  return q;
}

}  // namespace edgebench
