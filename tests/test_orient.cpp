// orient_mesh (prep's `orient` stage) and count_self_intersections on small known meshes.
#include <gtest/gtest.h>

#include <cmath>

#include "edgebench/core/orient.h"
#include "edgebench/core/outside_visibility.h"
#include "edgebench/core/quantize.h"
#include "test_meshes.h"

namespace edgebench {
namespace {

Mesh reversed(Mesh m) {
  for (size_t f = 0; f < m.face_count(); ++f) std::swap(m.faces[3 * f + 1], m.faces[3 * f + 2]);
  return m;
}

// Two meshes side by side as one (the second's vertices after the first's), the second moved by dx.
Mesh joined(const Mesh& a, Mesh b, float dx) {
  for (size_t i = 0; i < b.positions.size(); i += 3) b.positions[i] += dx;
  Mesh out = a;
  out.positions.insert(out.positions.end(), b.positions.begin(), b.positions.end());
  for (uint32_t v : b.faces) out.faces.push_back(v + uint32_t(a.vertex_count()));
  return out;
}

Mesh open_grid() { return dequantize_mesh(testing::grid(3)); }

// testing::unit_cube() winds its faces inward; this one bounds its volume outward.
Mesh outward_cube() { return reversed(testing::unit_cube()); }

TEST(Orient, ConsistentOutwardMeshesComeBackByteIdentical) {
  ASSERT_GT(mesh_quality(outward_cube()).signed_volume, 0);
  for (const Mesh& m : {outward_cube(), dequantize_mesh(testing::lattice_sphere(8, 12)), open_grid()}) {
    for (OrientMode mode : {OrientMode::Keep, OrientMode::Consistent, OrientMode::Outward}) {
      Mesh copy = m;
      const OrientReport r = orient_mesh(copy, mode);
      EXPECT_EQ(r.flipped_faces, 0u);
      EXPECT_FALSE(r.used_cgal);
      EXPECT_EQ(copy.faces, m.faces);
      EXPECT_EQ(copy.positions, m.positions);
    }
  }
}

TEST(Orient, AnInsideOutMeshTurnsOutward) {
  const Mesh sphere = dequantize_mesh(testing::lattice_sphere(8, 12));
  Mesh inside_out = reversed(sphere);
  ASSERT_LT(mesh_quality(inside_out).signed_volume, 0);
  Mesh kept = inside_out;
  EXPECT_EQ(orient_mesh(kept, OrientMode::Consistent).flipped_faces, 0u) << "consistent already: nothing to do";
  const OrientReport r = orient_mesh(inside_out, OrientMode::Outward);
  EXPECT_EQ(r.flipped_faces, sphere.face_count());
  EXPECT_GT(r.after.signed_volume, 0);
  EXPECT_EQ(r.after.outward_closed_components, 1u);
  EXPECT_EQ(inside_out.faces, sphere.faces) << "every face back as it was before reversing";
}

TEST(Orient, MixedWindingBecomesConsistentWithTheFewerFlips) {
  Mesh m = dequantize_mesh(testing::lattice_sphere(8, 12));
  size_t flipped = 0;
  for (size_t f = 0; f < m.face_count(); f += 5) std::swap(m.faces[3 * f + 1], m.faces[3 * f + 2]), ++flipped;
  ASSERT_GT(mesh_quality(m).inconsistent_edges, 0u);
  const OrientReport r = orient_mesh(m, OrientMode::Consistent);
  EXPECT_TRUE(r.used_cgal);
  EXPECT_EQ(r.after.inconsistent_edges, 0u);
  EXPECT_EQ(r.flipped_faces, flipped) << "the fifth that disagreed, not the four fifths that agreed";
  EXPECT_GT(r.after.signed_volume, 0);
}

// An open cone (a teepee: sides, no floor) around +Y, wound outward: apex on top.
Mesh teepee(int segments = 16) {
  Mesh m;
  m.positions = {0, 2, 0};
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    m.positions.insert(m.positions.end(), {float(std::cos(a)), 0.0f, float(std::sin(a))});
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t v = uint32_t(1 + i), w = uint32_t(1 + (i + 1) % segments);
    m.faces.insert(m.faces.end(), {0, w, v});  // counter-clockwise seen from outside
  }
  return m;
}

// The cube without its bottom (y = 0) face: an open box, wound as the cube.
Mesh open_box(const Mesh& cube) {
  Mesh m = cube;
  m.faces.clear();
  for (size_t f = 0; f < cube.face_count(); ++f) {
    const uint32_t* t = &cube.faces[3 * f];
    if (cube.positions[3 * t[0] + 1] == 0 && cube.positions[3 * t[1] + 1] == 0 && cube.positions[3 * t[2] + 1] == 0) continue;
    m.faces.insert(m.faces.end(), t, t + 3);
  }
  return m;
}

TEST(OutsideVisibility, FrontFacingShareOfClosedOpenAndFlatMeshes) {
  const Mesh sphere = dequantize_mesh(testing::lattice_sphere(8, 12));
  EXPECT_GT(*front_facing_share(outside_visibility(sphere)), 0.99);
  EXPECT_LT(*front_facing_share(outside_visibility(reversed(sphere))), 0.01);
  const double sheet = *front_facing_share(outside_visibility(open_grid()));
  EXPECT_NEAR(sheet, 0.5, 0.01) << "a flat sheet is seen alike from both sides";
  const double cone = *front_facing_share(outside_visibility(teepee()));
  EXPECT_GT(cone, 0.6) << "an open cone is seen mostly from outside";
  EXPECT_NEAR(*front_facing_share(outside_visibility(reversed(teepee()))), 1 - cone, 1e-12) << "counts swap with the winding";
  const FaceVisibility v = outside_visibility(sphere);
  std::vector<uint8_t> all(sphere.face_count(), 1);
  EXPECT_NEAR(*front_facing_share(v, all), *front_facing_share(outside_visibility(reversed(sphere))), 1e-12);
  EXPECT_EQ(v.rays, uint64_t(48 * 24 * 24));
  EXPECT_FALSE(front_facing_share(outside_visibility(Mesh{})));
}

// Issue 34: an open mesh with no closed part, inside-out (a mirrored export of a building), is
// turned to the side the outside sees.
TEST(Orient, AnInsideOutOpenMeshTurnsToTheSideTheOutsideSees) {
  const Mesh box = open_box(outward_cube());
  ASSERT_GT(mesh_quality(box).boundary_edges, 0u);
  ASSERT_GT(*front_facing_share(outside_visibility(box)), 0.6);
  Mesh inside_out = reversed(box);
  const OrientReport r = orient_mesh(inside_out, OrientMode::Outward);
  EXPECT_EQ(inside_out.faces, box.faces);
  EXPECT_EQ(r.patches_flipped_by_view, 1u);
  EXPECT_LT(*r.front_share_before, 0.4);
  EXPECT_GT(*r.front_share_after, 0.6);
  EXPECT_NEAR(*r.front_share_after, 1 - *r.front_share_before, 1e-12);
  Mesh again = box;
  EXPECT_EQ(orient_mesh(again, OrientMode::Outward).flipped_faces, 0u) << "already facing the outside";
  Mesh kept = reversed(box);
  const OrientReport k = orient_mesh(kept, OrientMode::Keep);
  EXPECT_EQ(k.flipped_faces, 0u);
  EXPECT_EQ(k.front_share_before, k.front_share_after) << "keep measures, changes nothing";
}

// Issue 34: a few small inside-out closed parts (tent pegs) no longer flip a large open part
// that faces the outside (the teepee), as the earlier "mirrored file" rule did.
TEST(Orient, InsideOutClosedPartsDoNotFlipAnOpenPartThatFacesOutside) {
  Mesh tent = teepee();
  Mesh pegs = joined(reversed(outward_cube()), reversed(outward_cube()), 3);
  for (size_t i = 0; i < pegs.positions.size(); ++i) pegs.positions[i] *= 0.1f;
  const Mesh both = joined(tent, pegs, 1.5f);
  Mesh m = both;
  const OrientReport r = orient_mesh(m, OrientMode::Outward);
  EXPECT_EQ(r.flipped_faces, pegs.face_count()) << "the pegs only";
  EXPECT_EQ(std::vector<uint32_t>(m.faces.begin(), m.faces.begin() + tent.faces.size()), tent.faces);
  EXPECT_EQ(r.after.outward_closed_components, 2u);
}

// A sheet seen alike from both sides has no evidence of its own: horizontal, it faces up.
TEST(Orient, AHorizontalSheetSeenAlikeFromBothSidesFacesUp) {
  Mesh floor;  // the grid in the y = 0 plane, facing down (-Y)
  const Mesh g = open_grid();
  for (size_t v = 0; v < g.vertex_count(); ++v) floor.positions.insert(floor.positions.end(), {g.positions[3 * v], 0.0f, g.positions[3 * v + 1]});
  floor.faces = g.faces;
  double n_y = 0;
  for (size_t f = 0; f < floor.face_count(); ++f) {
    const float* a = &floor.positions[3 * floor.faces[3 * f]];
    const float* b = &floor.positions[3 * floor.faces[3 * f + 1]];
    const float* c = &floor.positions[3 * floor.faces[3 * f + 2]];
    n_y += double(b[2] - a[2]) * (c[0] - a[0]) - double(b[0] - a[0]) * (c[2] - a[2]);
  }
  ASSERT_LT(n_y, 0) << "set up facing down";
  Mesh m = floor;
  const OrientReport r = orient_mesh(m, OrientMode::Outward);
  EXPECT_EQ(r.patches_undecided, 1u);
  EXPECT_EQ(m.faces, reversed(floor).faces);
  Mesh up = reversed(floor);
  EXPECT_EQ(orient_mesh(up, OrientMode::Outward).flipped_faces, 0u);
}

// A part that quantization closes up is turned outward in the quantized mesh.
TEST(Orient, ClosedPartsAfterQuantizationAreTurnedOutward) {
  QuantizedMesh inside_out = testing::lattice_sphere(6, 8);
  for (size_t f = 0; f < inside_out.face_count(); ++f) std::swap(inside_out.faces[3 * f + 1], inside_out.faces[3 * f + 2]);
  QuantizedMesh q = inside_out;
  EXPECT_EQ(turn_closed_components_outward(q), q.face_count());
  EXPECT_EQ(q.faces, testing::lattice_sphere(6, 8).faces);
  EXPECT_EQ(turn_closed_components_outward(q), 0u) << "outward already: untouched";
}

// A mirrored export: every part inside-out. The closed part says so; the open part, a flat
// sheet seen alike from both sides (no evidence of its own, not horizontal), follows it.
TEST(Orient, OpenPartsOfAMirroredFileFollowItsClosedParts) {
  const Mesh cube = outward_cube(), grid = open_grid();
  Mesh mirrored = reversed(joined(cube, grid, 3));
  const OrientReport r = orient_mesh(mirrored, OrientMode::Outward);
  EXPECT_EQ(r.flipped_faces, cube.face_count() + grid.face_count());
  EXPECT_EQ(mirrored.faces, joined(cube, grid, 3).faces);
  // Without a closed part there is no evidence: the open part keeps its winding.
  Mesh lone = reversed(grid);
  EXPECT_EQ(orient_mesh(lone, OrientMode::Outward).flipped_faces, 0u);
}

TEST(Orient, ModesParseAndName) {
  for (OrientMode m : {OrientMode::Keep, OrientMode::Consistent, OrientMode::Outward})
    EXPECT_EQ(parse_orient_mode(orient_mode_name(m)), m);
  EXPECT_FALSE(parse_orient_mode("inward"));
}

TEST(SelfIntersections, CrossingTrianglesAreCountedTouchingOnesAreNot) {
  Mesh crossing;
  crossing.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0,  0.2f, 0.2f, -1, 0.2f, 0.2f, 1, 2, 2, 0};
  crossing.faces = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(count_self_intersections(crossing, 100).pairs, 1u);
  EXPECT_EQ(count_self_intersections(testing::unit_cube(), 100).pairs, 0u);
  EXPECT_EQ(count_self_intersections(crossing, 0).pairs, 0u) << "budget 0: not computed";
  const Mesh two = joined(testing::unit_cube(), testing::unit_cube(), 0.5f);  // overlapping cubes
  const SelfIntersections s = count_self_intersections(two, 3);
  EXPECT_EQ(s.pairs, 3u);
  EXPECT_TRUE(s.capped);
}

}  // namespace
}  // namespace edgebench
