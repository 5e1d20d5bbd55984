// bpt and deepmesh (SPEC-NOTES "BPT and DeepMesh"): round trips, the grammar on every encoder
// output, and corrupted sequences refused at the exact token. Token identity with the public
// code is tests/python/test_patch_tokenizers.py (vectors the public code wrote) and
// scripts/patch_golden.py (the corpora, with the user's checkouts).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "edgebench/core/quantize.h"
#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"

namespace edgebench {
namespace {

const PatchCode* const kCodes[] = {&bpt_code(), &deepmesh_code()};

// Level of a model id under `code`: 0..levels-1, levels for a patch start, -1 otherwise.
int level_of(const PatchCode& code, int32_t id) {
  int32_t c = id - token::kCoord0, base = 0;
  for (int l = 0; l <= code.levels; ++l) {
    const int32_t s = code.sizes[l == code.levels ? 0 : l], n = s * s * s;
    if (c >= base && c < base + n) return l;
    base += n;
  }
  return -1;
}

std::vector<Mesh> float_meshes() {
  std::vector<Mesh> out = {dequantize_mesh(testing::lattice_sphere(12, 20)), dequantize_mesh(testing::grid(9)),
                           testing::unit_cube(), testing::tetrahedron()};
  std::mt19937 rng(7);
  for (int i = 0; i < 150; ++i) out.push_back(dequantize_mesh(testing::random_mesh(rng)));
  return out;
}

TEST(PatchTokenizers, NumberTheirCodesAsThePublicCode) {
  EXPECT_EQ(patch_start_base(bpt_code()), 512 + 4096);
  EXPECT_EQ(patch_code_vocabulary(bpt_code()), 512 + 4096 + 512);
  EXPECT_EQ(patch_start_base(deepmesh_code()), 64 + 512 + 4096);
  EXPECT_EQ(patch_code_vocabulary(deepmesh_code()), 64 + 512 + 4096 + 64);  // DeepMesh's BOS 4736, EOS 4737 follow
  // A one-face mesh at BPT's 128 bins: vertex (x, y, z) is block (x/16, y/16, z/16) in base 8, offset
  // 512 + (x%16, y%16, z%16) in base 16.
  QuantizedMesh m;
  m.bins = 128;
  m.coords = {17, 2, 127, 20, 2, 127, 17, 40, 3};
  m.faces = {0, 1, 2};
  Tokens t;
  EXPECT_EQ(patch_encode(bpt_code(), m, t), 1u);
  const int32_t b0 = 1 * 64 + 0 * 8 + 7, o0 = 512 + 1 * 256 + 2 * 16 + 15;
  ASSERT_GE(t.size(), 4u);
  // The centre is the first corner of highest degree (all 1): vertex 0, written whole.
  EXPECT_EQ(t[0] - token::kCoord0, b0);
  EXPECT_EQ(t[1] - token::kCoord0, o0);
  EXPECT_EQ(t[2] - token::kCoord0, 512 + 4 * 256 + 2 * 16 + 15) << "vertex 1 shares vertex 0's block: its offset alone";
}

TEST(PatchTokenizers, RoundTripEveryFaceAndFollowTheirGrammar) {
  size_t sequences = 0;
  for (const PatchCode* code : kCodes)
    for (const Mesh& mesh : float_meshes()) {
      const QuantizedMesh input = patch_prepare(mesh, code->bins);
      Tokens t;
      const size_t patches = patch_encode(*code, input, t);
      const DecodeResult d = patch_decode(*code, t);
      ASSERT_TRUE(d.ok()) << code->name << ": " << d.error->reason << " at " << d.error->index;
      EXPECT_TRUE(same_triangles(d.mesh, input, false)) << code->name << " " << testing::to_string(input);
      EXPECT_EQ(d.subsequences, patches);
      EXPECT_EQ(d.dropped_degenerate, 0u);
      const ValidationResult v = validate_patch_sequence(*code, t);
      ASSERT_TRUE(v.valid) << code->name << ": " << v.reason << " at " << v.error_index;
      EXPECT_EQ(v.faces, input.face_count());
      EXPECT_EQ(v.subsequences, patches);
      // Token by token, with BOS and EOS: every token allowed and in the mask (the mask costs
      // O(vocabulary) a token: on the first meshes only).
      ++sequences;
      if (sequences > 12) continue;
      PatchGrammar g(*code);
      std::vector<uint8_t> mask(size_t(g.vocabulary_size()));
      Tokens framed = {token::kBos};
      framed.insert(framed.end(), t.begin(), t.end());
      framed.push_back(token::kEos);
      for (size_t i = 0; i < framed.size(); ++i) {
        g.allowed_mask(mask);
        ASSERT_EQ(mask[size_t(framed[i])], 1) << code->name << " token " << i;
        ASSERT_TRUE(g.step(framed[i]));
      }
      EXPECT_TRUE(g.finished());
      EXPECT_TRUE(validate_patch_sequence(*code, framed, true).valid);
    }
  EXPECT_EQ(sequences, 2 * float_meshes().size());
}

// On a closed, consistently wound surface every patch is a consistent fan, so the one
// triangle the public code checks orients all of it: the winding comes back.
TEST(PatchTokenizers, KeepTheWindingOfAConsistentClosedSurface) {
  for (const PatchCode* code : kCodes) {
    const QuantizedMesh input = patch_prepare(dequantize_mesh(testing::lattice_sphere(12, 20)), code->bins);
    Tokens t;
    patch_encode(*code, input, t);
    EXPECT_TRUE(same_triangles(patch_decode(*code, t).mesh, input, true)) << code->name;
  }
}

TEST(PatchTokenizers, RefuseMeshesAtOtherBins) {
  EXPECT_THROW(
      {
        Tokens t;
        patch_encode(bpt_code(), testing::lattice_sphere(6, 8), t);
      },
      MeshError);
}

// Twelve kinds of corruption, each refused at the token where it happens, by the validator and
// the decoder alike (which keeps the faces before it).
TEST(PatchTokenizers, RefuseCorruptionsAtTheExactToken) {
  for (const PatchCode* code : kCodes) {
    const QuantizedMesh input = patch_prepare(dequantize_mesh(testing::lattice_sphere(40, 80)), code->bins);
    Tokens t;
    patch_encode(*code, input, t);
    const int last = code->levels - 1;
    // The first patch start, and the first offset-only vertex after the second patch's first ring vertex.
    size_t start = 0;
    while (start < t.size() && level_of(*code, t[start]) != code->levels) ++start;
    ASSERT_LT(start + 2 * size_t(code->levels), t.size()) << code->name << ": a second patch";
    size_t after = start + size_t(code->levels);  // the first ring vertex after the centre: every level
    size_t compressed = after + size_t(code->levels);
    ASSERT_EQ(level_of(*code, t[after]), 0);
    while (compressed < t.size() && (level_of(*code, t[compressed]) != last || level_of(*code, t[compressed - 1]) != last)) ++compressed;
    ASSERT_LT(compressed, t.size()) << code->name << ": a vertex written as its offset alone";
    struct Case {
      const char* what;
      Tokens tokens;
      size_t at;
    };
    std::vector<Case> cases;
    auto with = [&](size_t i, int32_t value) {
      Tokens c = t;
      c[i] = value;
      return c;
    };
    auto inserted = [&](size_t i, int32_t value) {
      Tokens c = t;
      c.insert(c.begin() + std::ptrdiff_t(i), value);
      return c;
    };
    auto cut = [&](size_t n) { return Tokens(t.begin(), t.begin() + std::ptrdiff_t(n)); };
    const int32_t vocabulary_end = token::kCoord0 + patch_code_vocabulary(*code);
    cases.push_back({"outside the vocabulary", with(5, vocabulary_end), 5});
    cases.push_back({"a finer level first", with(0, t[1]), 0});
    cases.push_back({"a patch start where the centre's next level is due", with(start + 1, t[start]), start + 1});
    cases.push_back({"the vertex after a centre without its coarse levels", with(after, t[after + size_t(last)]), after});
    {
      size_t coarse = compressed - 1;  // the current first-level id: the last one written before
      while (level_of(*code, t[coarse]) != 0) --coarse;
      cases.push_back({"a level repeated", inserted(compressed, t[coarse]), compressed});
    }
    cases.push_back({"the same vertex twice", inserted(compressed, t[compressed - 1]), compressed});
    cases.push_back({"EOS inside a vertex", inserted(start + 1, token::kEos), start + 1});
    {
      Tokens c = cut(after + size_t(code->levels));  // the new patch has its centre and one more vertex
      c.push_back(t[start]);
      cases.push_back({"a patch start before a face", c, after + size_t(code->levels)});
      Tokens e = cut(after + size_t(code->levels));
      e.push_back(token::kEos);
      cases.push_back({"EOS before a face", e, after + size_t(code->levels)});
    }
    {
      Tokens c = t;
      c.push_back(token::kEos);
      c.push_back(token::kPad);
      c.push_back(t[3]);
      cases.push_back({"a token after EOS", c, t.size() + 2});
    }
    cases.push_back({"a truncated vertex", cut(start + 1), start + 1});
    {
      // A patch (centre C, then A, then C again): C inside its own walk.
      auto whole = [&](int q) {
        Tokens w;
        for (int l = 0; l < code->levels; ++l) {
          int32_t base = 0, div = 1;
          for (int k = 0; k < l; ++k) base += code->sizes[k] * code->sizes[k] * code->sizes[k];
          for (int k = l + 1; k < code->levels; ++k) div *= code->sizes[k];
          const int32_t d = (q / div) % code->sizes[l];
          w.push_back(token::kCoord0 + base + (d * code->sizes[l] + d) * code->sizes[l] + d);  // (q, q, q)
        }
        return w;
      };
      Tokens c = whole(0), a = whole(code->bins - 1);
      c.insert(c.end(), a.begin(), a.end());
      const Tokens centre = whole(0);
      c.insert(c.end(), centre.begin(), centre.end());
      cases.push_back({"the centre inside its walk", c, c.size() - 1});
    }
    for (const Case& c : cases) {
      const ValidationResult v = validate_patch_sequence(*code, c.tokens);
      EXPECT_FALSE(v.valid) << code->name << ": " << c.what;
      EXPECT_EQ(v.error_index, c.at) << code->name << ": " << c.what << " (" << v.reason << ")";
      const DecodeResult d = patch_decode(*code, c.tokens);
      const bool has_eos = std::find(c.tokens.begin(), c.tokens.end(), token::kEos) != c.tokens.end();
      if (c.at < c.tokens.size() && !has_eos) {  // (the decoder first cuts the sequence at EOS)
        ASSERT_TRUE(d.error.has_value()) << code->name << ": " << c.what;
        EXPECT_EQ(d.error->index, c.at) << code->name << ": " << c.what;
      }
    }
    EXPECT_EQ(cases.size(), 12u);
  }
}

}  // namespace
}  // namespace edgebench
