// orient_mesh and count_self_intersections: the one translation unit that includes CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/iterator/counting_iterator.hpp>

#include <array>
#include <map>
#include <vector>

#include "edgebench/core/orient.h"

namespace edgebench {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::array<std::size_t, 3>;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

struct Soup {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  std::vector<uint32_t> source;  // per point: the mesh vertex it copies
};

Soup soup_of(const Mesh& m) {
  Soup s;
  for (size_t v = 0; v < m.vertex_count(); ++v)
    s.points.emplace_back(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
  for (size_t f = 0; f < m.face_count(); ++f) s.polygons.push_back({m.faces[3 * f], m.faces[3 * f + 1], m.faces[3 * f + 2]});
  return s;
}

// CGAL's orient_polygon_soup, which splits non-manifold vertices (appending copies of them);
// the copies map back to their vertex by position (the mesh is welded: one vertex per position).
// Returns false when CGAL had to cut the surface (non-manifold vertices, or a non-orientable one).
bool orient_soup(const Mesh& m, Soup& s) {
  const size_t n = s.points.size();
  const bool whole = PMP::orient_polygon_soup(s.points, s.polygons);
  std::map<std::array<double, 3>, uint32_t> by_position;
  for (uint32_t v = 0; v < n; ++v) by_position.emplace(std::array<double, 3>{s.points[v].x(), s.points[v].y(), s.points[v].z()}, v);
  s.source.resize(s.points.size());
  for (size_t v = 0; v < s.points.size(); ++v)
    s.source[v] = v < n ? uint32_t(v) : by_position.at({s.points[v].x(), s.points[v].y(), s.points[v].z()});
  if (s.polygons.size() != m.face_count()) throw MeshError("orient: CGAL changed the number of faces");
  return whole;
}

// Per face: CGAL's polygon runs against the face's winding.
std::vector<uint8_t> reversed_by_cgal(const Mesh& m, bool& cut) {
  Soup s = soup_of(m);
  cut = !orient_soup(m, s);
  std::vector<uint8_t> reversed(m.face_count(), 0);
  for (size_t f = 0; f < m.face_count(); ++f) {
    const uint32_t* t = &m.faces[3 * f];
    const Polygon& p = s.polygons[f];
    for (int k = 0; k < 3; ++k)
      if (s.source[p[size_t(k)]] == t[0]) reversed[f] = s.source[p[size_t((k + 1) % 3)]] != t[1];
  }
  return reversed;
}

void flip_face(Mesh& m, size_t f) { std::swap(m.faces[3 * f + 1], m.faces[3 * f + 2]); }

// CGAL orients each piece from an arbitrary seed face; a training set wants the artist's
// winding wherever it was consistent, so each component keeps the orientation most of its faces
// already had (docs/SPEC-NOTES.md).
void make_consistent(Mesh& m, const MeshComponents& c, bool& cut) {
  const std::vector<uint8_t> reversed = reversed_by_cgal(m, cut);
  std::vector<size_t> flips(c.components.size(), 0);
  for (size_t f = 0; f < m.face_count(); ++f) flips[c.face_component[f]] += reversed[f];
  for (size_t f = 0; f < m.face_count(); ++f) {
    const size_t k = c.face_component[f];
    const bool invert = 2 * flips[k] > c.components[k].faces;  // most faces would flip: flip the others instead
    if (bool(reversed[f]) != invert) flip_face(m, f);
  }
}

// Closed components of negative volume turn outward (each on its own: in game assets a closed
// part inside another is a separate solid, not a cavity). Open components follow the closed
// ones: when most closed faces were inside-out the file is mirrored, and its open parts are too.
void make_outward(Mesh& m, const MeshComponents& c) {
  size_t inside_out = 0, outward = 0;
  for (const ComponentSummary& s : c.components)
    if (s.closed) (s.signed_volume < 0 ? inside_out : outward) += s.faces;
  const bool mirrored = inside_out > outward;
  for (size_t f = 0; f < m.face_count(); ++f) {
    const ComponentSummary& s = c.components[c.face_component[f]];
    if (s.closed ? s.signed_volume < 0 : mirrored) flip_face(m, f);
  }
}

}  // namespace

std::optional<OrientMode> parse_orient_mode(std::string_view name) {
  if (name == "keep") return OrientMode::Keep;
  if (name == "consistent") return OrientMode::Consistent;
  if (name == "outward") return OrientMode::Outward;
  return std::nullopt;
}

std::string_view orient_mode_name(OrientMode mode) {
  return mode == OrientMode::Keep ? "keep" : mode == OrientMode::Consistent ? "consistent" : "outward";
}

OrientReport orient_mesh(Mesh& mesh, OrientMode mode) {
  OrientReport r;
  MeshComponents c;
  r.before = r.after = mesh_quality(mesh, &c);
  if (mode == OrientMode::Keep) return r;
  const std::vector<uint32_t> original = mesh.faces;
  if (r.before.inconsistent_edges > 0) {
    make_consistent(mesh, c, r.cut_by_cgal);
    r.used_cgal = true;
    r.after = mesh_quality(mesh, &c);
  }
  if (mode == OrientMode::Outward && r.after.outward_closed_components < r.after.closed_components) {
    make_outward(mesh, c);
    r.after = mesh_quality(mesh, &c);
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) r.flipped_faces += mesh.faces[3 * f + 1] != original[3 * f + 1];
  return r;
}

SelfIntersections count_self_intersections(const Mesh& m, size_t budget) {
  SelfIntersections out;
  if (budget == 0 || m.face_count() < 2) return out;
  Soup s = soup_of(m);
  orient_soup(m, s);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(s.points, s.polygons, sm);
  if (sm.number_of_faces() != m.face_count()) throw MeshError("self-intersections: CGAL could not build the surface");
  struct Stop {};
  auto share = [](const auto& a, const auto& b) {
    for (auto u : a)
      for (auto v : b)
        if (u == v) return true;
    return false;
  };
  auto corners = [&](SurfaceMesh::Face_index f) {
    const size_t i = size_t(f);
    return std::array<uint32_t, 3>{m.faces[3 * i], m.faces[3 * i + 1], m.faces[3 * i + 2]};
  };
  auto count = boost::make_function_output_iterator([&](const std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>& p) {
    // Two faces around a vertex CGAL split for being non-manifold only touch there: not counted.
    if (share(corners(p.first), corners(p.second)) && !share(s.polygons[size_t(p.first)], s.polygons[size_t(p.second)])) return;
    if (++out.pairs >= budget) throw Stop{};
  });
  try {
    PMP::self_intersections(sm, count);
  } catch (const Stop&) {
    out.capped = true;
  }
  return out;
}

}  // namespace edgebench
