// orient_mesh and count_self_intersections: the one translation unit that includes CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "edgebench/core/orient.h"
#include "edgebench/core/face_normals.h"
#include "edgebench/core/quantize.h"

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
  std::map<std::array<double, 3>, uint32_t> by_position;  // only when CGAL appended copies
  if (s.points.size() > n)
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

// A patch whose front and back counts differ by at most this share of its rays is seen about
// as much from either side (a sheet open to both, up to the rays' sampling).
constexpr double kTie = 0.02;

bool seen_alike(uint64_t front, uint64_t back) {
  const uint64_t larger = std::max(front, back), smaller = std::min(front, back);
  return double(larger - smaller) <= kTie * double(front + back);
}

// A closed component (or patch of one) with these counts for the winding it has now is
// reversed: by what is seen, or by its volume where that is undecided.
bool reverse_closed(uint64_t front, uint64_t back, double signed_volume) {
  return seen_alike(front, back) ? signed_volume < 0 : back > front;
}

// A patch turns to the side the outside sees more of (`seen`: rays on each face's front and
// back with the winding it has now). One seen about alike from both sides, or not at all, has
// no evidence of that kind: in a closed component it turns outward by the sign of the
// component's volume (each component on its own: in game assets a closed part inside another
// is a separate solid, not a cavity; the two rules agree on a closed surface that does not
// cross itself, and where they disagree, overlapping parts, what is seen wins); an open one
// that is mostly horizontal (ground, a track, a roof) faces up (+Y), as a viewer above it sees
// it; any other follows the closed parts: when most closed faces were inside-out the file is
// mirrored, and so is it.
void make_outward(Mesh& m, const MeshComponents& c, const FaceVisibility& seen, OrientReport& r) {
  size_t inside_out = 0, outward = 0;
  for (const ComponentSummary& s : c.components)
    if (s.closed) (s.signed_volume < 0 ? inside_out : outward) += s.faces;
  const bool mirrored = inside_out > outward;
  const std::vector<uint32_t>& patch = c.face_patch;
  const size_t patches = c.patches;
  std::vector<uint64_t> front(patches, 0), back(patches, 0);
  std::vector<double> up(patches, 0), area(patches, 0);  // twice the area: sum of n.y and of |n|
  for (size_t f = 0; f < m.face_count(); ++f) {
    const uint32_t p = patch[f];
    front[p] += seen.front[f], back[p] += seen.back[f];
    double n[3];
    face_cross(m.positions.data(), &m.faces[3 * f], n);
    up[p] += n[1], area[p] += std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  std::vector<uint8_t> flip_patch(patches, 0), decided(patches, 0);
  for (size_t f = 0; f < m.face_count(); ++f) {
    const uint32_t p = patch[f];
    if (decided[p]) continue;
    decided[p] = 1;
    const ComponentSummary& component = c.components[c.face_component[f]];
    if (component.closed) {
      flip_patch[p] = reverse_closed(front[p], back[p], component.signed_volume);
      r.patches_flipped_by_view += flip_patch[p] && component.signed_volume >= 0;
    } else if (!seen_alike(front[p], back[p])) {
      flip_patch[p] = back[p] > front[p];
      r.patches_flipped_by_view += flip_patch[p];
    } else {
      ++r.patches_undecided;
      flip_patch[p] = std::fabs(up[p]) >= 0.5 * area[p] ? up[p] < 0 : mirrored;
    }
  }
  for (size_t f = 0; f < m.face_count(); ++f)
    if (flip_patch[patch[f]]) flip_face(m, f);
}

// The outcome outward promises is what a viewer outside sees: a component whose faces the
// outside now sees less of from the front than with the file's winding (by more than the kTie
// share of its rays) goes back to the file's winding. It happens where the file's winding was
// right face by face but not consistent (a sheet folded so that its halves face the outside
// from opposite sides: making it consistent turns one half away). `seen` counts for
// `original`'s winding.
void keep_what_the_outside_saw_better(Mesh& m, const std::vector<uint32_t>& original, const MeshComponents& c,
                                      const FaceVisibility& seen, OrientReport& r) {
  const size_t K = c.components.size();
  std::vector<uint64_t> front_before(K, 0), front_after(K, 0), rays(K, 0);
  for (size_t f = 0; f < m.face_count(); ++f) {
    const bool reversed = m.faces[3 * f + 1] != original[3 * f + 1];
    const size_t k = c.face_component[f];
    front_before[k] += seen.front[f];
    front_after[k] += reversed ? seen.back[f] : seen.front[f];
    rays[k] += seen.front[f] + seen.back[f];
  }
  // Sheets seen alike from both sides may lose up to kTie of their rays to facing up.
  std::vector<uint8_t> restore(K, 0);
  for (size_t k = 0; k < K; ++k) {
    restore[k] = double(front_after[k]) < double(front_before[k]) - kTie * double(rays[k]);
    r.components_restored += restore[k];
  }
  for (size_t f = 0; f < m.face_count(); ++f)
    if (restore[c.face_component[f]]) std::copy_n(&original[3 * f], 3, &m.faces[3 * f]);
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

OrientReport orient_mesh(Mesh& mesh, OrientMode mode, const VisibilityOptions& visibility) {
  OrientReport r;
  MeshComponents c;
  r.before = r.after = mesh_quality(mesh, &c);
  FaceVisibility seen = outside_visibility(mesh, visibility);  // of the positions: computed once
  r.front_share_before = r.front_share_after = front_facing_share(seen);
  r.patches = c.patches;
  if (mode == OrientMode::Keep) return r;
  const std::vector<uint32_t> original = mesh.faces;
  auto reversed_faces = [&] {
    std::vector<uint8_t> reversed(mesh.face_count());
    for (size_t f = 0; f < mesh.face_count(); ++f) reversed[f] = mesh.faces[3 * f + 1] != original[3 * f + 1];
    return reversed;
  };
  if (r.before.inconsistent_edges > 0) {
    make_consistent(mesh, c, r.cut_by_cgal);
    r.used_cgal = true;
    r.after = mesh_quality(mesh, &c);
  }
  if (mode == OrientMode::Outward) {
    FaceVisibility now = seen;  // counts for the winding the faces have now
    const std::vector<uint8_t> reversed = reversed_faces();
    for (size_t f = 0; f < mesh.face_count(); ++f)
      if (reversed[f]) std::swap(now.front[f], now.back[f]);
    make_outward(mesh, c, now, r);
    keep_what_the_outside_saw_better(mesh, original, c, seen, r);
    r.after = mesh_quality(mesh, &c);
  }
  r.patches = c.patches;
  const std::vector<uint8_t> reversed = reversed_faces();
  for (uint8_t f : reversed) r.flipped_faces += f;
  r.front_share_after = front_facing_share(seen, reversed);
  return r;
}

size_t turn_closed_components_outward(QuantizedMesh& q, const VisibilityOptions& visibility) {
  MeshComponents c;
  const Mesh m = dequantize_mesh(q);
  const MeshQuality quality = mesh_quality(m, &c);
  if (quality.outward_closed_components == quality.closed_components) return 0;
  // As orient_mesh decides closed components: by volume, unless the outside clearly sees the
  // component's front more than its back.
  const FaceVisibility seen = outside_visibility(m, visibility);
  std::vector<uint64_t> front(c.components.size(), 0), back(c.components.size(), 0);
  for (size_t f = 0; f < q.face_count(); ++f) front[c.face_component[f]] += seen.front[f], back[c.face_component[f]] += seen.back[f];
  size_t flipped = 0;
  for (size_t f = 0; f < q.face_count(); ++f) {
    const size_t k = c.face_component[f];
    const ComponentSummary& s = c.components[k];
    if (s.closed && s.inconsistent_edges == 0 && s.signed_volume < 0 && reverse_closed(front[k], back[k], s.signed_volume))
      std::swap(q.faces[3 * f + 1], q.faces[3 * f + 2]), ++flipped;
  }
  return flipped;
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
