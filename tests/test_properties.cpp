// Property tests (rapidcheck): generated meshes of every kind round-trip through every tokenizer.
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <algorithm>
#include <map>
#include <random>

#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {

QuantizedMesh generated_mesh() {
  const auto seed = *rc::gen::arbitrary<uint32_t>();
  std::mt19937 rng(seed);
  return testing::random_mesh(rng);
}

// An EdgeRunner-vocabulary sequence of `subsequences` sub-sequences for m: 4F + 6S tokens that
// the standard detokenizer reads without error. Returns what it decoded.
DecodeResult decode_encoded(const QuantizedMesh& m, const Tokens& t, size_t subsequences) {
  RC_ASSERT(t.size() == 4 * m.face_count() + 6 * subsequences);
  DecodeResult d = decode_edgerunner(t);
  RC_ASSERT(d.ok());
  return d;
}

// The paper's twins with any face order and start edge: the walk is free to choose both.
TraversalPolicy generated_edgerunner_policy() {
  TraversalPolicy p = TraversalPolicy::edgerunner();
  p.face_order = *rc::gen::element(FaceOrder::MetoCentroid, FaceOrder::AsGiven);
  p.start_edge = *rc::gen::element(StartEdge::MetoBorderFirst, StartEdge::FaceFirst);
  p.shorter_loop_first = *rc::gen::arbitrary<bool>();
  return p;
}

TEST(Properties, EdgeRunnerRoundTripKeepsTrianglesAndOrientation) {
  EXPECT_TRUE(rc::check("edgerunner round trip (any face order, start edge, S rule)", [] {
    const QuantizedMesh m = generated_mesh();
    HalfEdgeEncoder enc(generated_edgerunner_policy());
    Tokens t;
    const size_t s = enc.encode(m, t);
    const DecodeResult d = decode_encoded(m, t, s);
    RC_ASSERT(same_triangles(d.mesh, m, true));
  }));
}

TEST(Properties, EdgeRunnerOptDecodesWithTheStandardDetokenizer) {
  EXPECT_TRUE(rc::check("edgerunner-opt round trip", [] {
    const QuantizedMesh m = generated_mesh();
    OptimizedEncoder enc;
    Tokens t;
    const size_t s = enc.encode(m, t);
    RC_ASSERT(validate_sequence(t).valid);
    const DecodeResult d = decode_encoded(m, t, s);
    RC_ASSERT(same_triangles(d.mesh, m, false));
    RC_ASSERT(same_triangles(d.mesh, m, true) == (enc.flipped_faces() == 0));
  }));
}

TEST(Properties, EdgeRunnerOptIsNeverWorseThanMetoOrEdgeRunner) {
  EXPECT_TRUE(rc::check("edgerunner-opt <= meto, edgerunner per mesh", [] {
    const QuantizedMesh m = generated_mesh();
    Tokens t;
    const size_t opt = OptimizedEncoder().encode(m, t);
    RC_ASSERT(opt <= HalfEdgeEncoder(TraversalPolicy::meto()).encode(m, t));
    RC_ASSERT(opt <= HalfEdgeEncoder(TraversalPolicy::edgerunner()).encode(m, t));
  }));
}

TEST(Properties, FlippingStripsRoundTripAndCountTheirFlips) {
  EXPECT_TRUE(rc::check("strips with flips round trip", [] {
    const QuantizedMesh m = generated_mesh();
    StripEncoder enc(/*allow_flips=*/true);
    Tokens t;
    const size_t s = enc.encode(m, t);
    const DecodeResult d = decode_encoded(m, t, s);
    RC_ASSERT(same_triangles(d.mesh, m, false));
    RC_ASSERT(same_triangles(d.mesh, m, true) == (enc.flipped_faces() == 0));
  }));
}

TEST(Properties, StripsKeepEveryFacesWinding) {
  EXPECT_TRUE(rc::check("strips round trip with winding", [] {
    const QuantizedMesh m = generated_mesh();
    Tokens t;
    StripEncoder().encode(m, t);
    const DecodeResult d = decode_edgerunner(t);
    RC_ASSERT(d.ok());
    RC_ASSERT(same_triangles(d.mesh, m, true));
  }));
}

TEST(Properties, MetoRoundTripKeepsTheTriangleSet) {
  EXPECT_TRUE(rc::check("meto round trip", [] {
    const QuantizedMesh m = generated_mesh();
    HalfEdgeEncoder enc(TraversalPolicy::meto());
    Tokens t;
    const size_t s = enc.encode(m, t);
    const DecodeResult d = decode_encoded(m, t, s);
    RC_ASSERT(same_triangles(d.mesh, m, false));
  }));
}

// meto as SPEC 3 states it, written plainly: recursion, and at S both border loops walked
// whole, as the release does. Faces in the given order, each started at its half-edge 0
// (FaceOrder::AsGiven, StartEdge::FaceFirst), so the oracle needs no sort. Fails the property
// when a loop does not close (the engine's loop measure relies on every loop closing).
class ReferenceMeto {
 public:
  explicit ReferenceMeto(const QuantizedMesh& m)
      : m_(m), twin_(3 * m.face_count(), -1), face_done_(m.face_count()), flipped_(m.face_count()),
        vertex_done_(m.vertex_count()) {
    std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> on_edge;
    for (uint32_t h = 0; h < twin_.size(); ++h)
      on_edge[std::minmax(start(h), end(h))].push_back(h);
    for (const auto& [edge, hs] : on_edge)
      if (hs.size() >= 2) twin_[hs[0]] = int32_t(hs[1]), twin_[hs[1]] = int32_t(hs[0]);
    for (uint32_t h = 0; h < twin_.size(); ++h)
      if (twin_[h] < 0) vertex_done_[start(h)] = vertex_done_[end(h)] = 1;
  }
  Tokens encode() {
    for (uint32_t f = 0; f < m_.face_count(); ++f) submesh(3 * f);
    return out_;
  }

 private:
  uint32_t corner(uint32_t h, uint32_t k) const { return m_.faces[h - h % 3 + (h % 3 + k) % 3]; }
  uint32_t tip(uint32_t h) const { return corner(h, 0); }
  uint32_t start(uint32_t h) const { return corner(h, flipped_[h / 3] ? 2 : 1); }
  uint32_t end(uint32_t h) const { return corner(h, flipped_[h / 3] ? 1 : 2); }
  uint32_t next(uint32_t h) const { return h - h % 3 + (h % 3 + (flipped_[h / 3] ? 2 : 1)) % 3; }
  uint32_t prev(uint32_t h) const { return h - h % 3 + (h % 3 + (flipped_[h / 3] ? 1 : 2)) % 3; }
  bool done(int32_t h) const { return h < 0 || face_done_[uint32_t(h) / 3]; }
  void vertex(uint32_t v) {
    for (int a = 0; a < 3; ++a) out_.push_back(token::kCoord0 + m_.coords[3 * size_t(v) + a]);
  }
  size_t loop_length(uint32_t from, bool forward) const {
    auto step = [&](uint32_t h) { return forward ? next(h) : prev(h); };
    size_t length = 0, steps = 0;
    uint32_t cur = from;
    do {
      ++length;
      cur = step(cur);
      while (!done(twin_[cur])) {
        cur = step(uint32_t(twin_[cur]));
        RC_ASSERT(++steps <= 100 * twin_.size());
      }
    } while (cur != from);
    return length;
  }
  void submesh(uint32_t c) {
    if (face_done_[c / 3]) return;
    out_.push_back(token::kB);
    vertex(tip(c)), vertex(start(c)), vertex(end(c));
    vertex_done_[start(c)] = vertex_done_[end(c)] = 1;
    face(c, true);
  }
  void face(uint32_t c, bool first) {
    face_done_[c / 3] = 1;
    if (!first) {
      const uint32_t o = uint32_t(twin_[c]);
      if (start(c) != end(o) || end(c) != start(o)) flipped_[c / 3] = 1;
      vertex(tip(c));
    }
    const int32_t right = twin_[next(c)], left = twin_[prev(c)];
    if (!vertex_done_[tip(c)]) {
      vertex_done_[tip(c)] = 1;
      out_.push_back(token::kN), face(uint32_t(right), false);
    } else if (done(left) && done(right)) {
      return;
    } else if (done(left)) {
      out_.push_back(token::kN), face(uint32_t(right), false);
    } else if (done(right)) {
      out_.push_back(token::kP), face(uint32_t(left), false);
    } else if (loop_length(uint32_t(right), true) < loop_length(uint32_t(left), false)) {
      out_.push_back(token::kN), face(uint32_t(right), false), submesh(uint32_t(left));
    } else {
      out_.push_back(token::kP), face(uint32_t(left), false), submesh(uint32_t(right));
    }
  }

  const QuantizedMesh& m_;
  std::vector<int32_t> twin_;
  std::vector<uint8_t> face_done_, flipped_, vertex_done_;
  Tokens out_;
};

TEST(Properties, MetoLoopMeasureAgreesWithWalkingBothLoopsWhole) {
  EXPECT_TRUE(rc::check("meto's S rule on meshes of any winding", [] {
    QuantizedMesh m = generated_mesh();
    const double p_flip = *rc::gen::element(0.0, 0.1, 0.5);
    std::mt19937 rng(*rc::gen::arbitrary<uint32_t>());
    for (size_t f = 0; f < m.face_count(); ++f)
      if (std::bernoulli_distribution(p_flip)(rng)) std::swap(m.faces[3 * f + 1], m.faces[3 * f + 2]);
    TraversalPolicy policy = TraversalPolicy::meto();
    policy.face_order = FaceOrder::AsGiven;
    policy.start_edge = StartEdge::FaceFirst;
    Tokens t;
    HalfEdgeEncoder(policy).encode(m, t);
    RC_ASSERT(t == ReferenceMeto(m).encode());
  }));
}

TEST(Properties, NaiveAndAmtRoundTrip) {
  EXPECT_TRUE(rc::check("naive and amt round trip", [] {
    const QuantizedMesh m = generated_mesh();
    Tokens t;
    naive_encode(m, t);
    RC_ASSERT(t.size() == 9 * m.face_count());
    const DecodeResult n = naive_decode(t);
    RC_ASSERT(n.ok());
    RC_ASSERT(same_triangles(n.mesh, m, true));
    const QuantizedMesh amt = amt_prepare(dequantize_mesh(m));
    const size_t strips = amt_encode(amt, t);
    RC_ASSERT(amt.face_count() == 0 || t.size() == 3 * amt.face_count() + 7 * strips - 1);
    const DecodeResult a = amt_decode(t);
    RC_ASSERT(a.ok());
    RC_ASSERT(same_triangles(a.mesh, amt, false));
  }));
}

TEST(Properties, EncoderOutputFollowsTheGrammar) {
  EXPECT_TRUE(rc::check("grammar accepts encoder output", [] {
    const QuantizedMesh m = generated_mesh();
    HalfEdgeEncoder enc(*rc::gen::element(TraversalPolicy::edgerunner(), TraversalPolicy::meto()));
    Tokens t{token::kBos};
    Tokens body;
    enc.encode(m, body);
    t.insert(t.end(), body.begin(), body.end());
    t.push_back(token::kEos);
    RC_ASSERT(validate_sequence(t, 512, true).valid);
  }));
}

TEST(Properties, AnyIntSequenceDecodesWithoutCrashing) {
  EXPECT_TRUE(rc::check("decoders survive token soup", [](const std::vector<int32_t>& soup) {
    for (TokenizerKind k : all_tokenizers()) {
      const DecodeResult d = detokenize(k, soup);
      RC_ASSERT(d.ok() || !d.error->reason.empty());
      RC_ASSERT(!d.error || d.error->index <= soup.size());
    }
  }));
}

}  // namespace
}  // namespace edgebench
