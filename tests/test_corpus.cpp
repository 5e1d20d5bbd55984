// Round trips on the development corpus: real artist-made meshes (../shared/CORPUS.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "edgebench/core/load.h"
#include "edgebench/metrics/tokenizer_stats.h"

namespace edgebench {
namespace {
namespace fs = std::filesystem;

std::string corpus_dir() {
  const char* env = std::getenv("EDGEBENCH_CORPUS");
  return env ? env : EDGEBENCH_CORPUS;
}

const Corpus& corpus() {
  static const Corpus c = [] {
    if (!fs::is_directory(corpus_dir())) return Corpus{};
    return load_corpus(collect_mesh_files({corpus_dir()}), CorpusOptions{});
  }();
  return c;
}

class DevelopmentCorpus : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::is_directory(corpus_dir()))
        << "development corpus missing at " << corpus_dir() << ": run scripts/fetch-corpus.sh";
    ASSERT_GT(corpus().meshes.size(), 500u) << "expected the ~570 corpus meshes of 1..4000 faces";
  }
};

TEST_F(DevelopmentCorpus, EveryTokenizerRoundTripsEveryMesh) {
  for (TokenizerKind k : all_tokenizers()) {
    const TokenizerStats s = measure_tokenizer(k, corpus(), {.min_timing_seconds = 0});
    EXPECT_EQ(s.roundtrip_exact_rate, 1.0) << tokenizer_name(k) << ": " << ::testing::PrintToString(s.roundtrip_failures);
    EXPECT_GT(s.meshes, 500u);
  }
}

TEST_F(DevelopmentCorpus, EdgeRunnerPreservesOrientationAndMetoFlipsSome) {
  const TokenizerStats er = measure_tokenizer(TokenizerKind::EdgeRunner, corpus(), {.min_timing_seconds = 0});
  ASSERT_TRUE(er.orientation_preserved_rate);
  EXPECT_EQ(*er.orientation_preserved_rate, 1.0);
  const TokenizerStats meto = measure_tokenizer(TokenizerKind::Meto, corpus(), {.min_timing_seconds = 0});
  ASSERT_TRUE(meto.orientation_preserved_rate);
  EXPECT_LT(*meto.orientation_preserved_rate, 1.0) << "the release flips faces on real assets";
}

TEST_F(DevelopmentCorpus, EdgeRunnerOptNeedsFewerSubsequencesThanMetoAndFewerTokensThanAmt) {
  const StatsOptions once{.min_timing_seconds = 0};
  const TokenizerStats opt = measure_tokenizer(TokenizerKind::EdgeRunnerOpt, corpus(), once);
  const TokenizerStats meto = measure_tokenizer(TokenizerKind::Meto, corpus(), once);
  const TokenizerStats amt = measure_tokenizer(TokenizerKind::Amt, corpus(), once);
  EXPECT_EQ(opt.roundtrip_exact_rate, 1.0) << "decoded by the standard EdgeRunner detokenizer";
  ASSERT_TRUE(opt.orientation_preserved_rate);
  EXPECT_EQ(*opt.orientation_preserved_rate, 1.0);
  EXPECT_LE(opt.subsequences_mean, 0.75 * meto.subsequences_mean);
  EXPECT_LT(opt.compression_ratio_mean, amt.compression_ratio_mean);
  EXPECT_LT(opt.compression_ratio_total, amt.compression_ratio_total);
}

TEST_F(DevelopmentCorpus, EdgeRunnerTokenCountIs4FPlus6S) {
  HalfEdgeEncoder enc;
  Tokens t;
  for (const auto& m : corpus().meshes) {
    const size_t s = enc.encode(m.mesh.quantized, t);
    ASSERT_EQ(t.size(), 4 * m.mesh.quantized.face_count() + 6 * s) << m.path;
  }
}

TEST_F(DevelopmentCorpus, GlbExportsLoadToTheSameMesh) {
  // assimp's own exporter turns corpus files into real binary glTF with a node hierarchy.
  const std::string dir = std::string(EDGEBENCH_TEST_TMP) + "/glb";
  fs::create_directories(dir);
  size_t checked = 0;
  for (size_t i = 0; i < corpus().meshes.size() && checked < 8; i += 37) {
    const auto& m = corpus().meshes[i];
    const std::string glb = dir + "/" + std::to_string(i) + ".glb";
    const std::string cmd = "assimp export '" + m.path + "' '" + glb + "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) continue;
    const PreparedMesh back = prepare_mesh(load_mesh(glb, {.keep_attributes = false}));
    EXPECT_TRUE(same_triangles(back.quantized, m.mesh.quantized, true)) << m.path;
    ++checked;
  }
  EXPECT_GE(checked, 6u);
}

}  // namespace
}  // namespace edgebench
