// Tokenizers on hand-made meshes: reference vectors, token counts, round trips, orientation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <random>

#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {
using namespace testing;

// SPEC 3's reference vector for meto's cube, raw meto ids.
const std::vector<int32_t> kCubeMetoRaw = {
    2, 502, 15, 502, 502, 15, 15, 15, 15, 15, 0, 15, 15, 502, 0, 15, 502, 15, 0, 502, 502, 15, 0, 502, 15, 15, 1,
    502, 502, 502, 0, 502, 15, 502, 1, 15, 15, 502, 1, 15, 502, 502, 0, 15, 502, 15, 1, 502, 502, 15, 1, 502, 502, 502};

Tokens encode(TraversalPolicy policy, const QuantizedMesh& m, size_t* subsequences = nullptr) {
  HalfEdgeEncoder encoder(policy);
  Tokens t;
  const size_t s = encoder.encode(m, t);
  if (subsequences) *subsequences = s;
  return t;
}

TEST(Quantize, CubeCornersLandOnTheSpecBins) {
  const QuantizedMesh q = cube_quantized();
  ASSERT_EQ(q.vertex_count(), 8u);
  // bound 0.95: x = -0.95 -> int(0.05 * 256) = 12; x = 0.95 -> int(1.95 * 256) = 499.
  for (uint16_t c : q.coords) EXPECT_TRUE(c == 12 || c == 499) << c;
}

TEST(Meto, CubeGivesTheSpecReferenceVector) {
  Tokens want = kCubeMetoRaw;
  for (auto& t : want) t += token::kMetoRawOffset;
  EXPECT_EQ(encode(TraversalPolicy::meto(), cube_quantized()), want);
}

struct Case {
  std::string name;
  QuantizedMesh mesh;
};

std::vector<Case> shapes() {
  std::vector<Case> cases;
  cases.push_back({"cube", cube_quantized()});
  cases.push_back({"single triangle", single_triangle()});
  cases.push_back({"open grid", grid(7)});
  cases.push_back({"4000-face grid", grid(40, 50, 512)});
  cases.push_back({"closed sphere", lattice_sphere(9, 14)});
  QuantizedMesh several = grid(3);
  append(several, lattice_sphere(5, 7), 100);
  append(several, single_triangle(), 200);
  cases.push_back({"three components", several});
  QuantizedMesh holes = grid(9);
  for (int f : {40, 41, 42, 90, 91, 130}) holes.faces.erase(holes.faces.begin() + 3 * f, holes.faces.begin() + 3 * f + 3);
  cases.push_back({"grid with holes", holes});
  QuantizedMesh fin = grid(4);  // a third face on an interior edge
  fin.coords.insert(fin.coords.end(), {100, 100, 300});
  fin.faces.insert(fin.faces.end(), {fin.faces[3], fin.faces[4], uint32_t(fin.vertex_count() - 1)});
  cases.push_back({"non-manifold edge", fin});
  QuantizedMesh bowtie;  // two fans that share only their centre vertex
  bowtie.coords = {200, 200, 7, 100, 200, 7, 100, 100, 7, 200, 100, 7, 300, 200, 7, 300, 300, 7, 200, 300, 7};
  bowtie.faces = {0, 1, 2, 0, 2, 3, 0, 4, 5, 0, 5, 6};
  cases.push_back({"non-manifold vertex (bowtie)", bowtie});
  QuantizedMesh flipped = lattice_sphere(6, 8);
  for (size_t f = 0; f < flipped.face_count(); f += 3) std::swap(flipped.faces[3 * f + 1], flipped.faces[3 * f + 2]);
  cases.push_back({"inconsistent orientation", flipped});
  return cases;
}

TEST(EdgeRunner, TokenCountIs4FPlus6S) {
  for (const auto& c : shapes()) {
    size_t s = 0;
    const Tokens t = encode(TraversalPolicy::edgerunner(), c.mesh, &s);
    EXPECT_EQ(t.size(), 4 * c.mesh.face_count() + 6 * s) << c.name;
    EXPECT_EQ(size_t(std::count(t.begin(), t.end(), token::kB)), s) << c.name;
  }
}

TEST(RoundTrip, EveryTokenizerGivesBackTheTriangleSet) {
  for (const auto& c : shapes()) {
    for (auto policy : {TraversalPolicy::edgerunner(), TraversalPolicy::meto()}) {
      const Tokens t = encode(policy, c.mesh);
      const DecodeResult d = decode_edgerunner(t);
      ASSERT_TRUE(d.ok()) << c.name << ": " << d.error->reason;
      EXPECT_TRUE(same_triangles(d.mesh, c.mesh, false)) << c.name << " " << to_string(d.mesh);
      EXPECT_TRUE(validate_sequence(t).valid) << c.name;
    }
    Tokens naive;
    naive_encode(c.mesh, naive);
    const DecodeResult n = naive_decode(naive);
    ASSERT_TRUE(n.ok()) << c.name;
    EXPECT_TRUE(same_triangles(n.mesh, c.mesh, true)) << c.name;
  }
}

TEST(EdgeRunnerOpt, StripsRoundTripEveryShapeWithTheirWinding) {
  for (const auto& c : shapes()) {
    StripEncoder enc;
    Tokens t;
    const size_t s = enc.encode(c.mesh, t);
    EXPECT_EQ(t.size(), 4 * c.mesh.face_count() + 6 * s) << c.name;
    const DecodeResult d = decode_edgerunner(t);
    ASSERT_TRUE(d.ok()) << c.name;
    EXPECT_TRUE(same_triangles(d.mesh, c.mesh, true)) << c.name;
  }
  Tokens cube;
  EXPECT_EQ(StripEncoder().encode(cube_quantized(), cube), 1u) << "a cube is one strip";
}

// The fewest sub-sequences of its three walks; the winding is kept unless meto's walk won by
// flipping faces, and then the flips are counted.
TEST(EdgeRunnerOpt, TakesTheWalkWithTheFewestSubsequences) {
  for (const auto& c : shapes()) {
    OptimizedEncoder opt;
    Tokens t, other;
    const size_t s = opt.encode(c.mesh, t);
    EXPECT_EQ(t.size(), 4 * c.mesh.face_count() + 6 * s) << c.name;
    EXPECT_LE(s, StripEncoder().encode(c.mesh, other)) << c.name;
    EXPECT_LE(s, HalfEdgeEncoder(TraversalPolicy::edgerunner()).encode(c.mesh, other)) << c.name;
    EXPECT_LE(s, HalfEdgeEncoder(TraversalPolicy::meto()).encode(c.mesh, other)) << c.name;
    const DecodeResult d = decode_edgerunner(t);
    ASSERT_TRUE(d.ok()) << c.name;
    EXPECT_TRUE(same_triangles(d.mesh, c.mesh, false)) << c.name;
    EXPECT_EQ(same_triangles(d.mesh, c.mesh, true), opt.flipped_faces() == 0) << c.name;
  }
}

TEST(EdgeRunner, EveryFaceKeepsItsOrientation) {
  for (const auto& c : shapes()) {
    const DecodeResult d = decode_edgerunner(encode(TraversalPolicy::edgerunner(), c.mesh));
    EXPECT_TRUE(same_triangles(d.mesh, c.mesh, true)) << c.name;
  }
}

TEST(Meto, FlipsInconsistentlyOrientedFacesLikeTheRelease) {
  const auto cases = shapes();
  const auto& flipped = cases.back();
  ASSERT_EQ(flipped.name, "inconsistent orientation");
  const DecodeResult d = decode_edgerunner(encode(TraversalPolicy::meto(), flipped.mesh));
  EXPECT_TRUE(same_triangles(d.mesh, flipped.mesh, false));
  EXPECT_FALSE(same_triangles(d.mesh, flipped.mesh, true)) << "meto writes each sub-sequence consistently oriented";
}

TEST(Meto, TakesTheShorterLoopWhereEdgeRunnerTakesN) {
  // On a closed mesh the two policies differ only in S cases; the sphere has some.
  const QuantizedMesh sphere = lattice_sphere(9, 14);
  EXPECT_NE(encode(TraversalPolicy::meto(), sphere), encode(TraversalPolicy::edgerunner(), sphere));
}

// Copies of one grid shifted by whole cells: a face of each copy has the centroid of the next
// cell's face in the copy before it, so centroid keys tie across components (never inside one,
// never at two components' first faces). meto's order is then unique whatever the order
// among equal keys: the encoder, which skips meto's own sort there, must give the same tokens
// for every order of the faces.
TEST(Meto, EqualCentroidsAcrossComponentsGiveTokensIndependentOfFaceOrder) {
  const QuantizedMesh cell = grid(4, 3, 64);
  const uint16_t step = cell.coords[3];  // vertex 1 is one cell along x
  QuantizedMesh m;
  m.bins = 512;
  for (int k = 0; k < 4; ++k) {
    const uint32_t base = uint32_t(m.vertex_count());
    for (size_t v = 0; v < cell.vertex_count(); ++v)
      m.coords.insert(m.coords.end(), {uint16_t(cell.coords[3 * v] + k * step), cell.coords[3 * v + 1], cell.coords[3 * v + 2]});
    for (uint32_t i : cell.faces) m.faces.push_back(base + i);
  }
  const Tokens expected = encode(TraversalPolicy::meto(), m);
  ASSERT_TRUE(same_triangles(decode_edgerunner(expected).mesh, m, false));
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<uint32_t> order(m.face_count());
    for (uint32_t f = 0; f < order.size(); ++f) order[f] = f;
    std::shuffle(order.begin(), order.end(), rng);
    QuantizedMesh shuffled = m;
    for (size_t f = 0; f < order.size(); ++f)
      std::copy_n(&m.faces[3 * size_t(order[f])], 3, &shuffled.faces[3 * f]);
    EXPECT_EQ(encode(TraversalPolicy::meto(), shuffled), expected) << "trial " << trial;
  }
}

// meto's face order written out from its definition: faces by centroid (y, z, x sums) with
// std::sort on the face indices, components numbered in that order across shared edges, then
// std::sort by (component, centroid). Manifold meshes only (an edge's two faces are neighbours).
std::vector<uint32_t> meto_face_order(const QuantizedMesh& m) {
  const size_t F = m.face_count();
  std::vector<std::array<uint32_t, 3>> key(F, {0, 0, 0});
  for (size_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint16_t* c = &m.coords[3 * size_t(m.faces[3 * f + k])];
      key[f][0] += c[1], key[f][1] += c[2], key[f][2] += c[0];
    }
  std::vector<uint32_t> order(F);
  for (uint32_t f = 0; f < F; ++f) order[f] = f;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> faces_of_edge;
  for (uint32_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.faces[3 * f + k], b = m.faces[3 * f + (k + 1) % 3];
      faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  std::vector<int> component(F, -1);
  int components = 0;
  for (uint32_t start : order) {
    if (component[start] >= 0) continue;
    std::vector<uint32_t> stack = {start};
    component[start] = components;
    while (!stack.empty()) {
      const uint32_t f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = m.faces[3 * f + k], b = m.faces[3 * f + (k + 1) % 3];
        for (uint32_t g : faces_of_edge[{std::min(a, b), std::max(a, b)}])
          if (component[g] < 0) component[g] = components, stack.push_back(g);
      }
    }
    ++components;
  }
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return component[a] != component[b] ? component[a] < component[b] : key[a] < key[b];
  });
  return order;
}

// Flat pillows (testing::flat_pillow): every top face has the centroid of the bottom face
// under it, in the same component. The encoder keeps the counting passes' order for such runs
// of equal keys until the walk meets one with two faces unvisited, then takes meto's order (and
// takes it from the start when two components' first faces tie): its tokens must equal a walk
// in meto's order from the start (the faces put in that order, walked as given). Manifold, so
// the twins do not depend on the faces' order. Fails with either of the two checks disabled.
TEST(Meto, EqualCentroidsInsideAComponentFollowMetosOwnSort) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 24; ++trial) {
    QuantizedMesh m;
    m.bins = 512;
    // Up to three pillows of one cell size at a shift of 0 or 1 cell: pillows at one shift
    // overlap, their first faces tie too (which component meto numbers first).
    const int pillows = 1 + trial % 3, step = 5 + int(rng() % 4);
    for (int p = 0; p < pillows; ++p) {
      const int n = 3 + int(rng() % 6), dx = int(rng() % 2) * step;
      append(m, flat_pillow(n, step, dx), 0);
    }
    // Some faces' corners rotated, so the border-first start edge is not always corner 0.
    for (size_t f = 0; f < m.face_count(); ++f)
      if (rng() % 3 == 0) std::rotate(&m.faces[3 * f], &m.faces[3 * f + 1], &m.faces[3 * f + 3]);
    QuantizedMesh in_order = m;
    const std::vector<uint32_t> order = meto_face_order(m);
    for (size_t i = 0; i < order.size(); ++i) std::copy_n(&m.faces[3 * size_t(order[i])], 3, &in_order.faces[3 * i]);
    TraversalPolicy as_given = TraversalPolicy::meto();
    as_given.face_order = FaceOrder::AsGiven;
    EXPECT_EQ(encode(TraversalPolicy::meto(), m), encode(as_given, in_order)) << "trial " << trial;
  }
}

TEST(Amt, TokenCountIs3FPlus7SMinus1AndRoundTrips) {
  for (const auto& c : shapes()) {
    Mesh m = dequantize_mesh(c.mesh);
    const QuantizedMesh amt = amt_prepare(m);
    Tokens t;
    const size_t strips = amt_encode(amt, t);
    EXPECT_EQ(t.size(), 3 * amt.face_count() + 7 * strips - 1) << c.name;
    const DecodeResult d = amt_decode(t);
    ASSERT_TRUE(d.ok()) << c.name << ": " << d.error->reason;
    EXPECT_TRUE(same_triangles(d.mesh, amt, false)) << c.name;
    EXPECT_EQ(d.subsequences, strips) << c.name;
  }
}

TEST(Amt, RawIdsMatchMeshAnythingNumbering) {
  const Tokens t = {token::kCoord0 + 0, token::kCoord0 + 127, token::kCoord0 + 5, token::kB, token::kCoord0 + 1};
  EXPECT_EQ(amt_to_raw(t), (std::vector<int32_t>{0, 127, 5, 128, 1}));
}

TEST(Naive, OrdersVerticesZYXAndFacesLexicographically) {
  QuantizedMesh m;
  m.coords = {5, 5, 9, 1, 1, 1, 7, 2, 1};  // sorted by z, y, x: v1 (z=1,y=1), v2 (z=1,y=2), v0 (z=9)
  m.faces = {0, 1, 2};
  Tokens t;
  naive_encode(m, t);
  // Ranks: v1 -> 0, v2 -> 1, v0 -> 2; face (2, 0, 1) rotates to (0, 1, 2): v1, v2, v0.
  const Tokens want = {7, 7, 7, 13, 8, 7, 11, 11, 15};
  EXPECT_EQ(t, want);
}

TEST(Encoder, RejectsDirtyInputWithAClearError) {
  QuantizedMesh m = single_triangle();
  m.faces = {0, 1, 1};
  HalfEdgeEncoder e;
  Tokens t;
  EXPECT_THROW(e.encode(m, t), MeshError);
  m.faces = {0, 1, 9};
  EXPECT_THROW(e.encode(m, t), MeshError);
}

TEST(Encoder, EmptyMeshGivesNoTokens) {
  QuantizedMesh m;
  Tokens t{1, 2, 3};
  EXPECT_EQ(HalfEdgeEncoder().encode(m, t), 0u);
  EXPECT_TRUE(t.empty());
}

TEST(Decoder, ReportsTheFirstErrorAndKeepsWhatDecoded) {
  const QuantizedMesh sphere = lattice_sphere(5, 6);
  Tokens t = encode(TraversalPolicy::edgerunner(), sphere);
  const size_t faces = sphere.face_count();
  Tokens bad = t;
  bad.insert(bad.begin() + 10 + 4 * 3, 999);  // after the first face and three N/P faces
  const DecodeResult d = decode_edgerunner(bad);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error->index, 22u);
  EXPECT_NE(d.error->reason.find("999"), std::string::npos) << d.error->reason;
  EXPECT_EQ(d.mesh.face_count(), 4u);
  EXPECT_LT(d.mesh.face_count(), faces);
}

TEST(Decoder, AdversarialSequencesGiveErrorsNotCrashes) {
  const std::vector<std::pair<std::string, Tokens>> cases = {
      {"only coordinates", {6, 7, 8, 9}},
      {"N before B", {token::kN, 6, 6, 6}},
      {"truncated after B", {token::kB}},
      {"truncated inside a vertex", {token::kB, 6, 7, 8, 9, 10}},
      {"out of range", {token::kB, 600}},
      {"negative", {-5}},
      {"EOS then junk", {token::kEos, 6}},
      {"BOS twice", {token::kBos, token::kBos}},
  };
  for (const auto& [name, t] : cases) {
    const DecodeResult d = decode_edgerunner(t);
    ASSERT_FALSE(d.ok()) << name;
    EXPECT_FALSE(d.error->reason.empty()) << name;
    EXPECT_LE(d.error->index, t.size()) << name;
  }
  EXPECT_TRUE(decode_edgerunner(Tokens{}).ok());
  EXPECT_TRUE(decode_edgerunner(Tokens{token::kBos, token::kEos, token::kPad}).ok());
}

}  // namespace
}  // namespace edgebench

namespace edgebench {
namespace {

// Near-duplicate dedupe (issue 15): a copy whose vertices moved by a bin (another tool's
// re-quantization) has the same shape; the same face count in another shape does not.
TEST(ShapeSignature, SameShapeWithinABinDifferentShapeNot) {
  const QuantizedMesh sphere = lattice_sphere(12, 24);
  QuantizedMesh jittered = sphere;
  std::mt19937 rng(7);
  for (uint16_t& c : jittered.coords) c = uint16_t(std::clamp(int(c) + int(rng() % 3) - 1, 0, 511));
  EXPECT_TRUE(same_shape(shape_signature(sphere), shape_signature(jittered)));
  QuantizedMesh flattened = sphere, shifted = sphere;
  for (size_t v = 0; v < sphere.vertex_count(); ++v) {
    flattened.coords[3 * v + 2] = uint16_t(256 + (int(sphere.coords[3 * v + 2]) - 256) * 9 / 10);
    shifted.coords[3 * v] = uint16_t(std::min(511, sphere.coords[3 * v] + 4));
  }
  EXPECT_FALSE(same_shape(shape_signature(sphere), shape_signature(flattened))) << "10% flatter";
  EXPECT_FALSE(same_shape(shape_signature(sphere), shape_signature(shifted))) << "4 bins to the side";
  const QuantizedMesh cube = cube_quantized();
  EXPECT_FALSE(same_shape(shape_signature(cube), shape_signature(sphere)));
  EXPECT_TRUE(same_shape(shape_signature(cube), shape_signature(cube)));
}

}  // namespace
}  // namespace edgebench
