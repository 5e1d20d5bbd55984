// Topology by vertex index (topology.h).
#include "edgebench/core/topology.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace edgebench {
namespace {

struct DirectedEdge {
  uint32_t lo, hi, face;
  bool forward;  // runs lo -> hi
  bool operator<(const DirectedEdge& o) const { return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : face < o.face; }
};

uint32_t find(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

void face_normal(const Mesh& m, size_t f, double n[3]) {
  const float* p[3];
  for (int k = 0; k < 3; ++k) p[k] = &m.positions[3 * size_t(m.faces[3 * f + k])];
  const double u[3] = {double(p[1][0]) - p[0][0], double(p[1][1]) - p[0][1], double(p[1][2]) - p[0][2]};
  const double v[3] = {double(p[2][0]) - p[0][0], double(p[2][1]) - p[0][1], double(p[2][2]) - p[0][2]};
  n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
}

bool is_zero_area_face(const Mesh& m, size_t f) {
  double n[3];
  face_normal(m, f, n);
  return n[0] == 0 && n[1] == 0 && n[2] == 0;
}

namespace {

// Vertices whose incident faces split into more than one fan (faces joined across edges at that vertex).
size_t count_non_manifold_vertices(const Mesh& m, const std::vector<DirectedEdge>& edges) {
  const size_t F = m.face_count();
  std::vector<uint32_t> corner_parent(3 * F);  // corner (f, k): union corners sharing an edge at one vertex
  std::iota(corner_parent.begin(), corner_parent.end(), 0u);
  auto corner = [&](uint32_t f, uint32_t v) {
    for (uint32_t k = 0; k < 3; ++k)
      if (m.faces[3 * f + k] == v) return 3 * f + k;
    return 3 * f;
  };
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    if (j - i == 2)  // a manifold edge joins the fans of both its vertices
      for (uint32_t v : {edges[i].lo, edges[i].hi}) {
        const uint32_t a = find(corner_parent, corner(edges[i].face, v)), b = find(corner_parent, corner(edges[i + 1].face, v));
        corner_parent[a] = b;
      }
    i = j;
  }
  std::vector<uint32_t> fans(m.vertex_count(), 0);
  for (uint32_t c = 0; c < 3 * F; ++c)
    if (find(corner_parent, c) == c) ++fans[m.faces[c]];
  return size_t(std::count_if(fans.begin(), fans.end(), [](uint32_t n) { return n > 1; }));
}

}  // namespace

namespace {

std::vector<DirectedEdge> directed_edges(const Mesh& m, size_t& degenerate_faces) {
  std::vector<DirectedEdge> edges;
  edges.reserve(3 * m.face_count());
  for (uint32_t f = 0; f < m.face_count(); ++f) {
    const uint32_t* t = &m.faces[3 * size_t(f)];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || is_zero_area_face(m, f)) ++degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const uint32_t s = t[k], e = t[(k + 1) % 3];
      if (s != e) edges.push_back({std::min(s, e), std::max(s, e), f, s < e});
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// Calls visit(first, count) for each run of edges between the same two vertices.
template <class Visit>
void for_each_edge(const std::vector<DirectedEdge>& edges, Visit visit) {
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    visit(i, j - i);
    i = j;
  }
}

// Patches: faces joined across interior manifold edges their two faces run oppositely.
void label_patches(const std::vector<DirectedEdge>& edges, size_t faces, MeshComponents& c) {
  std::vector<uint32_t> parent(faces);
  std::iota(parent.begin(), parent.end(), 0u);
  for_each_edge(edges, [&](size_t i, size_t n) {
    if (n == 2 && edges[i].forward != edges[i + 1].forward) parent[find(parent, edges[i + 1].face)] = find(parent, edges[i].face);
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
void label_components(const std::vector<DirectedEdge>& edges, size_t faces, MeshComponents& c) {
  std::vector<uint32_t> parent(faces);
  std::iota(parent.begin(), parent.end(), 0u);
  for_each_edge(edges, [&](size_t i, size_t n) {
    for (size_t k = i + 1; k < i + n; ++k) parent[find(parent, edges[k].face)] = find(parent, edges[i].face);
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
  const std::vector<DirectedEdge> edges = directed_edges(m, q.degenerate_faces);
  MeshComponents local;
  MeshComponents& c = components ? *components : local;
  label_components(edges, q.faces, c);
  if (components) label_patches(edges, q.faces, c);
  std::vector<uint32_t> rim(m.vertex_count());  // vertices joined by boundary edges
  std::iota(rim.begin(), rim.end(), 0u);
  std::vector<uint8_t> on_rim(m.vertex_count(), 0);
  size_t interior = 0, consistent = 0;
  for_each_edge(edges, [&](size_t i, size_t n) {
    ComponentSummary& owner = c.components[c.face_component[edges[i].face]];
    if (n != 2) owner.closed = false;
    if (n == 1) {
      ++q.boundary_edges;
      rim[find(rim, edges[i].lo)] = find(rim, edges[i].hi);
      on_rim[edges[i].lo] = on_rim[edges[i].hi] = 1;
    }
    if (n >= 3) ++q.non_manifold_edges, ++owner.non_manifold_edges;
    if (n == 2) {
      ++interior;
      const bool opposite = edges[i].forward != edges[i + 1].forward;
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
