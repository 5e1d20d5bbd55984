// edgerunner-compact (SPEC-NOTES "edgerunner-compact"): exact round trips with every face's
// winding, the canonical grammar on every encoder output, and corruptions refused at the exact
// token. Its compression against BPT on real meshes: tests/test_corpus.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "edgebench/core/quantize.h"
#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {

constexpr int32_t kStart = token::kCoord0, kBlock = kStart + 512, kOffset = kBlock + 512, kResidual = kOffset + 4096,
                  kStepOffset = kResidual + 2 * 4096, kStepBlock = kStepOffset + 2 * 4096, kEnd = kStepBlock + 2 * 512;

QuantizedMesh at_128(const Mesh& m) { return prepare_mesh(m, {0.95, 128}).quantized; }

std::vector<QuantizedMesh> meshes() {
  std::vector<QuantizedMesh> out = {at_128(dequantize_mesh(testing::lattice_sphere(30, 50))), at_128(dequantize_mesh(testing::grid(20))),
                                    at_128(testing::unit_cube()), at_128(testing::tetrahedron())};
  std::mt19937 rng(11);
  for (int i = 0; i < 150; ++i) {
    QuantizedMesh q = at_128(dequantize_mesh(testing::random_mesh(rng)));
    if (q.face_count() > 0) out.push_back(q);
  }
  return out;
}

TEST(CompactTokenizer, VocabularyIsContiguousAndFitsInt16) {
  EXPECT_EQ(CompactGrammar().vocabulary_size(), kEnd);
  EXPECT_LE(kEnd, 32768);
  EXPECT_EQ(tokenizer_info(TokenizerKind::EdgeRunnerCompact).fixed_bins, 128);
  EXPECT_TRUE(tokenizer_info(TokenizerKind::EdgeRunnerCompact).keeps_orientation);
}

TEST(CompactTokenizer, RoundTripsEveryFaceWithItsWindingAndFollowsItsGrammar) {
  CompactEncoder encoder;
  size_t checked_masks = 0, one_token_steps = 0, steps = 0;
  for (const QuantizedMesh& m : meshes()) {
    Tokens t;
    const size_t subsequences = encoder.encode(m, t);
    const DecodeResult d = compact_decode(t);
    ASSERT_TRUE(d.ok()) << d.error->reason << " at " << d.error->index << "\n" << testing::to_string(m);
    EXPECT_TRUE(same_triangles(d.mesh, m, true)) << testing::to_string(m);
    EXPECT_EQ(d.subsequences, subsequences);
    const ValidationResult v = validate_compact_sequence(t);
    ASSERT_TRUE(v.valid) << v.reason << " at " << v.error_index;
    EXPECT_EQ(v.faces, m.face_count());
    for (int32_t x : t) one_token_steps += x >= kResidual && x < kStepBlock, steps += x >= kResidual;
    if (checked_masks++ >= 6) continue;
    CompactGrammar g;
    std::vector<uint8_t> mask(size_t(g.vocabulary_size()));
    Tokens framed = {token::kBos};
    framed.insert(framed.end(), t.begin(), t.end());
    framed.push_back(token::kEos);
    for (size_t i = 0; i < framed.size(); ++i) {
      if (i % 7 == 0) {  // the mask costs O(vocabulary): every seventh token
        g.allowed_mask(mask);
        ASSERT_EQ(mask[size_t(framed[i])], 1) << i;
      }
      ASSERT_TRUE(g.step(framed[i])) << i << ": " << g.reject_reason(framed[i]);
    }
    EXPECT_TRUE(g.finished());
  }
  EXPECT_GT(one_token_steps, steps * 3 / 4) << "most steps are one token";
}

TEST(CompactTokenizer, ATokenizerInputAtOtherBinsIsRequantizedFromTheSameNormalization) {
  const Mesh sphere = dequantize_mesh(testing::lattice_sphere(10, 16));
  const PreparedMesh at_512 = prepare_mesh(sphere);
  const QuantizedMesh input = tokenizer_input(TokenizerKind::EdgeRunnerCompact, at_512);
  EXPECT_EQ(input.bins, 128);
  EXPECT_EQ(input.coords, at_128(sphere).coords);
  EXPECT_EQ(input.faces, at_128(sphere).faces);
  EXPECT_EQ(tokenize(TokenizerKind::EdgeRunnerCompact, at_512).tokens, encode_mesh(TokenizerKind::EdgeRunnerCompact, input).tokens);
  Tokens t;
  EXPECT_THROW(CompactEncoder().encode(at_512.quantized, t), MeshError);
}

// Thirteen kinds of corruption, each refused at the token where it happens, by the validator
// and the decoder alike.
TEST(CompactTokenizer, RefusesCorruptionsAtTheExactToken) {
  const QuantizedMesh m = at_128(dequantize_mesh(testing::lattice_sphere(30, 50)));
  Tokens t;
  CompactEncoder().encode(m, t);
  ASSERT_GT(t.size(), 200u);
  auto grammar_before = [&](size_t k) {
    CompactGrammar g(false);
    for (size_t i = 0; i < k; ++i) g.step(t[i]);
    return g;
  };
  // A token at position k of `t` among [first, last) whose reason contains `why`.
  auto find_token = [&](size_t k, int32_t first, int32_t last, const std::string& why) -> int32_t {
    const CompactGrammar g = grammar_before(k);
    for (int32_t x = first; x < last; ++x)
      if (g.reject_reason(x).find(why) != std::string::npos) return x;
    return -1;
  };
  // The first step position from `from` on at which some token of the range draws `why`.
  auto find_case = [&](size_t from, int32_t first, int32_t last, const std::string& why, int32_t& token) {
    for (size_t k = from; k < t.size(); ++k) {
      if (t[k] < kResidual) continue;
      if ((token = find_token(k, first, last, why)) >= 0) return k;
    }
    return t.size();
  };
  struct Case {
    const char* what;
    Tokens tokens;
    size_t at;
  };
  std::vector<Case> cases;
  auto replaced = [&](size_t k, int32_t x) {
    Tokens c = t;
    c[k] = x;
    return c;
  };
  auto inserted = [&](size_t k, int32_t x) {
    Tokens c = t;
    c.insert(c.begin() + std::ptrdiff_t(k), x);
    return c;
  };
  cases.push_back({"outside the vocabulary", replaced(40, kEnd), 40});
  cases.push_back({"a step first", replaced(0, kResidual), 0});
  cases.push_back({"a step where the first vertex's offset is due", replaced(1, kResidual), 1});
  cases.push_back({"EOS inside the first face", inserted(2, token::kEos), 2});
  size_t step = 0;
  while (t[step] < kResidual) ++step;
  {
    const CompactGrammar g = grammar_before(step);
    int32_t block = 0;
    while (!g.is_allowed(kStepBlock + block)) ++block;
    Tokens c(t.begin(), t.begin() + std::ptrdiff_t(step));
    c.push_back(kStepBlock + block);
    c.push_back(kStepBlock + block);
    cases.push_back({"a block where a step's offset is due", c, step + 1});
  }
  int32_t x;
  size_t k = find_case(step + 5, kStepOffset, kStepBlock, "two equal corners", x);
  ASSERT_LT(k, t.size());
  cases.push_back({"a step repeating a gate corner", replaced(k, x), k});
  k = find_case(step + 5, kStepOffset, kStepBlock, "residual reaches", x);
  ASSERT_LT(k, t.size());
  cases.push_back({"an offset where the residual reaches", replaced(k, x), k});
  k = find_case(step + 5, kStepBlock, kEnd, "equal to the current", x);
  ASSERT_LT(k, t.size());
  cases.push_back({"a new block equal to the current one", replaced(k, x), k});
  k = find_case(0, kResidual, kStepOffset, "leaves the 128 bins", x);
  ASSERT_LT(k, t.size()) << "a step near the edge of the bins";
  cases.push_back({"a residual leaving the bins", replaced(k, x), k});
  {
    // After a step block, its offset where the residual would have reached.
    const CompactGrammar g = grammar_before(step + 5);
    int32_t block = -1, offset = -1;
    for (int32_t b = 0; b < 512 && offset < 0; ++b) {
      CompactGrammar h = g;
      if (!h.step(kStepBlock + b)) continue;
      for (int32_t o = 0; o < 4096; ++o)
        if (h.reject_reason(kOffset + o).find("residual reaches") != std::string::npos) {
          block = b, offset = o;
          break;
        }
    }
    ASSERT_GE(offset, 0);
    Tokens c(t.begin(), t.begin() + std::ptrdiff_t(step + 5));
    c.push_back(kStepBlock + block);
    c.push_back(kOffset + offset);
    cases.push_back({"a block and offset where the residual reaches", c, step + 6});
  }
  {
    Tokens c = t;
    c.push_back(token::kEos);
    c.push_back(token::kPad);
    c.push_back(kResidual);
    cases.push_back({"a token after EOS", c, t.size() + 2});
  }
  cases.push_back({"a truncated first face", Tokens(t.begin(), t.begin() + 3), 3});
  cases.push_back({"the first face's vertex twice", replaced(2, t[1]), 2});
  for (const Case& c : cases) {
    const ValidationResult v = validate_compact_sequence(c.tokens);
    EXPECT_FALSE(v.valid) << c.what;
    EXPECT_EQ(v.error_index, c.at) << c.what << " (" << v.reason << ")";
    const bool has_eos = std::find(c.tokens.begin(), c.tokens.end(), token::kEos) != c.tokens.end();
    if (c.at < c.tokens.size() && !has_eos) {
      const DecodeResult d = compact_decode(c.tokens);
      ASSERT_TRUE(d.error.has_value()) << c.what;
      EXPECT_EQ(d.error->index, c.at) << c.what;
    }
  }
  EXPECT_EQ(cases.size(), 13u);
}

}  // namespace
}  // namespace edgebench

namespace edgebench {
namespace {

// FaceBounds: EOS masked until min_faces faces, only EOS once max_faces are (both grammars).
TEST(CompactTokenizer, FaceBoundsHoldEosBackAndForceIt) {
  const QuantizedMesh m = at_128(dequantize_mesh(testing::lattice_sphere(8, 12)));
  Tokens t;
  CompactEncoder().encode(m, t);
  CompactGrammar g(false, {2, 5});
  size_t i = 0;
  for (; g.faces() < 2; ++i) {
    if (g.at_boundary() && g.faces() < 2 && i > 0) {
      EXPECT_FALSE(g.is_allowed(token::kEos)) << g.faces();
    }
    ASSERT_TRUE(g.step(t[i]));
  }
  EXPECT_TRUE(g.is_allowed(token::kEos));
  while (g.faces() < 5) ASSERT_TRUE(g.step(t[i++]));
  EXPECT_FALSE(g.is_allowed(t[i])) << "only EOS after max_faces";
  EXPECT_NE(g.reject_reason(t[i]).find("max_faces"), std::string::npos);
  EXPECT_TRUE(g.step(token::kEos));
  for (const PatchCode* code : {&bpt_code(), &deepmesh_code()}) {
    const QuantizedMesh input = patch_prepare(dequantize_mesh(testing::lattice_sphere(8, 12)), code->bins);
    patch_encode(*code, input, t);
    PatchGrammar p(*code, false, {2, 5});
    size_t k = 0;
    while (p.faces() < 5) {
      if (p.at_boundary() && p.faces() < 2) {
        EXPECT_FALSE(p.is_allowed(token::kEos));
      }
      ASSERT_TRUE(p.step(t[k++])) << code->name << " " << k;
    }
    EXPECT_FALSE(p.is_allowed(t[k])) << code->name;
    EXPECT_TRUE(p.is_allowed(token::kEos)) << code->name;
  }
  EXPECT_THROW(CompactGrammar(true, {3, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace edgebench
