// orient_mesh (prep's `orient` stage) and count_self_intersections on small known meshes.
#include <gtest/gtest.h>

#include "edgebench/core/orient.h"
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

// A mirrored export: every part inside-out. The closed part says so; the open part follows it.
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
