// Property tests (rapidcheck): generated meshes of every kind round-trip through every tokenizer.
#include <gtest/gtest.h>
#include <rapidcheck.h>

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
