// The decoding grammar: masks, validation, and agreement with the detokenizer.
#include <gtest/gtest.h>

#include <random>

#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {

std::vector<uint8_t> mask_of(const Grammar& g) {
  std::vector<uint8_t> m(size_t(g.vocabulary_size()));
  g.allowed_mask(m);
  return m;
}

// The tokens the grammar allows next, ascending.
std::vector<int32_t> allowed_tokens(const Grammar& g) {
  const std::vector<uint8_t> m = mask_of(g);
  std::vector<int32_t> allowed;
  for (int32_t t = 0; t < int32_t(m.size()); ++t)
    if (m[size_t(t)]) allowed.push_back(t);
  return allowed;
}

size_t count(const std::vector<uint8_t>& m) { return size_t(std::count(m.begin(), m.end(), uint8_t(1))); }

TEST(Grammar, MasksFollowTheSequenceShape) {
  Grammar g;
  EXPECT_EQ(g.vocabulary_size(), 518);
  auto m = mask_of(g);
  EXPECT_EQ(count(m), 1u);
  EXPECT_EQ(m[token::kBos], 1);
  ASSERT_TRUE(g.step(token::kBos));
  m = mask_of(g);  // B or EOS; no N/P before the first B
  EXPECT_EQ(count(m), 2u);
  EXPECT_EQ(m[token::kB], 1);
  EXPECT_EQ(m[token::kEos], 1);
  ASSERT_TRUE(g.step(token::kB));
  for (int i = 0; i < 9; ++i) {
    m = mask_of(g);
    EXPECT_EQ(count(m), 512u) << i;
    EXPECT_EQ(m[token::kCoord0], 1);
    EXPECT_EQ(m[token::kN], 0);
    ASSERT_TRUE(g.step(token::kCoord0 + i));
  }
  m = mask_of(g);
  EXPECT_EQ(count(m), 4u);  // N, P, B, EOS
  EXPECT_TRUE(m[token::kN] && m[token::kP] && m[token::kB] && m[token::kEos]);
  ASSERT_TRUE(g.step(token::kP));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(g.step(token::kCoord0 + 100));
  ASSERT_TRUE(g.step(token::kEos));
  EXPECT_TRUE(g.finished());
  m = mask_of(g);
  EXPECT_EQ(count(m), 1u);
  EXPECT_EQ(m[token::kPad], 1);
}

TEST(Grammar, RejectedTokensLeaveTheStateAndSayWhy) {
  Grammar g;
  EXPECT_FALSE(g.step(token::kB));
  EXPECT_NE(g.reject_reason(token::kB).find("expected BOS"), std::string::npos);
  EXPECT_FALSE(g.step(-1));
  EXPECT_NE(g.reject_reason(-1).find("out of range"), std::string::npos);
  EXPECT_FALSE(g.step(518));
  EXPECT_TRUE(g.step(token::kBos));
  EXPECT_NE(g.reject_reason(token::kN).find("before any B"), std::string::npos);
  EXPECT_TRUE(g.reject_reason(token::kB).empty());
}

TEST(Grammar, SmallerVocabularyForFewerBins) {
  Grammar g(128);
  EXPECT_EQ(g.vocabulary_size(), 134);
  g.step(token::kBos);
  g.step(token::kB);
  EXPECT_TRUE(g.is_allowed(token::kCoord0 + 127));
  EXPECT_FALSE(g.is_allowed(token::kCoord0 + 128));
}

TEST(Validate, StrictAndLenientForms) {
  HalfEdgeEncoder enc;
  Tokens t;
  enc.encode(testing::cube_quantized(), t);
  const auto lenient = validate_sequence(t);
  EXPECT_TRUE(lenient.valid) << lenient.reason;
  EXPECT_EQ(lenient.faces, 12u);
  EXPECT_FALSE(validate_sequence(t, 512, true).valid);
  Tokens strict = t;
  strict.insert(strict.begin(), token::kBos);
  strict.push_back(token::kEos);
  EXPECT_TRUE(validate_sequence(strict, 512, true).valid);
  EXPECT_FALSE(validate_sequence(Tokens{}, 512, true).valid);
  const auto truncated = validate_sequence(std::span<const int32_t>(t.data(), t.size() - 1));
  EXPECT_FALSE(truncated.valid);
  EXPECT_EQ(truncated.error_index, t.size() - 1);
}

// Random token soup: the decoder and the validator must agree on validity and on the position
// of the first error, and never crash.
TEST(Grammar, DecoderAndValidatorAgreeOnRandomSequences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20000; ++trial) {
    const int len = int(rng() % 40);
    Tokens t;
    const bool well_formed_start = rng() % 2;
    if (well_formed_start) {
      t = {token::kBos, token::kB};
      for (int i = 0; i < 9; ++i) t.push_back(token::kCoord0 + int(rng() % 512));
    }
    for (int i = 0; i < len; ++i) {
      switch (rng() % 6) {
        case 0: t.push_back(int32_t(rng() % 7)); break;
        case 1: t.push_back(int32_t(int64_t(rng()) - (int64_t(1) << 31))); break;
        default: t.push_back(token::kCoord0 + int32_t(rng() % 520)); break;
      }
    }
    const ValidationResult v = validate_sequence(t);
    const DecodeResult d = decode_edgerunner(t);
    ASSERT_EQ(v.valid, d.ok()) << trial;
    if (!v.valid) {
      ASSERT_EQ(v.error_index, d.error->index) << trial;
    }
  }
}

// Real sequences with one token changed, dropped or inserted (and sometimes framed by BOS, EOS
// and PAD): the decoder's fast reader for well-formed input and its grammar-driven reader must
// give the validator's verdict, error index and face count.
TEST(Grammar, DecoderAndValidatorAgreeOnMutatedRealSequences) {
  std::mt19937 rng(19);
  Tokens clean;
  HalfEdgeEncoder().encode(testing::lattice_sphere(6, 8), clean);  // B, N and P all occur
  const int32_t choices[] = {token::kPad, token::kBos, token::kEos, token::kN, token::kP, token::kB,
                             token::kCoord0, token::kCoord0 + 511, token::kCoord0 + 512, -1};
  for (int trial = 0; trial < 5000; ++trial) {
    Tokens t = clean;
    const size_t at = rng() % (t.size() + 1);
    const int32_t token = choices[rng() % std::size(choices)];
    switch (rng() % 3) {
      case 0: if (at < t.size()) t[at] = token; break;
      case 1: if (at < t.size()) t.erase(t.begin() + long(at)); break;
      default: t.insert(t.begin() + long(at), token); break;
    }
    if (rng() % 2) {
      t.insert(t.begin(), token::kBos);
      t.push_back(token::kEos);
      t.resize(t.size() + rng() % 3, token::kPad);
    }
    const ValidationResult v = validate_sequence(t);
    const DecodeResult d = decode_edgerunner(t);
    ASSERT_EQ(v.valid, d.ok()) << trial;
    if (v.valid) {
      ASSERT_EQ(v.faces, d.mesh.face_count() + d.dropped_degenerate) << trial;
    } else {
      ASSERT_EQ(v.error_index, d.error->index) << trial;
    }
  }
}

// Walking the masks: sampling only allowed tokens always gives a valid, decodable sequence.
TEST(Grammar, SamplingFromTheMaskAlwaysDecodes) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    Grammar g;
    Tokens t;
    while (!g.finished() && t.size() < 400) {
      const std::vector<int32_t> allowed = allowed_tokens(g);
      ASSERT_FALSE(allowed.empty());
      int32_t next = allowed[rng() % allowed.size()];
      if (t.size() > 300 && g.is_allowed(token::kEos)) next = token::kEos;
      ASSERT_TRUE(g.step(next));
      t.push_back(next);
    }
    if (!g.finished()) continue;
    EXPECT_TRUE(validate_sequence(t, 512, true).valid);
    EXPECT_TRUE(decode_edgerunner(t).ok());
  }
}

// Face bounds: random walks through the masks end with a face count inside [min, max].
TEST(Grammar, FaceBoundsHoldOnRandomWalks) {
  std::mt19937 rng(23);
  for (const FaceBounds b : {FaceBounds{10, SIZE_MAX}, FaceBounds{3, 5}, FaceBounds{1, 1}}) {
    for (int trial = 0; trial < 200; ++trial) {
      Grammar g(512, true, b);
      Tokens t;
      while (!g.finished() && t.size() < 2000) {
        const std::vector<int32_t> allowed = allowed_tokens(g);
        ASSERT_FALSE(allowed.empty());
        // EOS often once allowed (else the walk never ends), otherwise any allowed token.
        const bool stop = g.is_allowed(token::kEos) && rng() % 4 == 0;
        const int32_t next = stop ? token::kEos : allowed[rng() % allowed.size()];
        ASSERT_TRUE(g.step(next));
        t.push_back(next);
      }
      ASSERT_TRUE(g.finished());
      const ValidationResult v = validate_sequence(t, 512, true);
      ASSERT_TRUE(v.valid);
      EXPECT_GE(v.faces, b.min_faces);
      EXPECT_LE(v.faces, b.max_faces);
      EXPECT_EQ(v.faces, g.faces());
    }
  }
  Grammar g(512, true, {2, 2});
  ASSERT_TRUE(g.step(token::kBos));
  EXPECT_NE(g.reject_reason(token::kEos).find("min_faces"), std::string::npos);
  EXPECT_THROW(Grammar(512, true, {3, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace edgebench
