// Round trips on the development corpus: real artist-made meshes (../shared/CORPUS.md).
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "edgebench/load/load.h"
#include "edgebench/load/load_isolated.h"
#include "edgebench/core/orient.h"
#include "edgebench/core/outside_visibility.h"
#include "edgebench/core/quantize.h"
#include "edgebench/core/similarity.h"
#include "edgebench/metrics/tokenizer_stats.h"
#include "edgebench/tokenizer/grammar.h"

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

// edgerunner-opt's claim (issue 19): on the whole corpus at least 25% fewer sub-sequences than
// meto, on no mesh more than meto or edgerunner, every sequence decoded by the standard
// detokenizer, the winding kept wherever no face was flipped, fewer tokens than AMT.
void expect_edgerunner_opt_bound(const Corpus& corpus) {
  OptimizedEncoder opt;
  HalfEdgeEncoder meto(TraversalPolicy::meto()), edgerunner(TraversalPolicy::edgerunner());
  Tokens t, other;
  size_t opt_total = 0, meto_total = 0, kept_winding = 0;
  for (const auto& m : corpus.meshes) {
    const QuantizedMesh& q = m.mesh.quantized;
    const size_t s = opt.encode(q, t);
    const size_t s_meto = meto.encode(q, other);
    ASSERT_LE(s, s_meto) << m.path;
    ASSERT_LE(s, edgerunner.encode(q, other)) << m.path;
    const DecodeResult d = decode_edgerunner(t);
    ASSERT_TRUE(d.ok() && same_triangles(d.mesh, q, false)) << m.path;
    if (opt.flipped_faces() == 0) {
      ASSERT_TRUE(same_triangles(d.mesh, q, true)) << m.path;
      ++kept_winding;
    }
    opt_total += s;
    meto_total += s_meto;
  }
  EXPECT_LE(double(opt_total), 0.75 * double(meto_total)) << opt_total << " vs meto " << meto_total;
  const StatsOptions once{.min_timing_seconds = 0};
  const TokenizerStats o = measure_tokenizer(TokenizerKind::EdgeRunnerOpt, corpus, once);
  const TokenizerStats amt = measure_tokenizer(TokenizerKind::Amt, corpus, once);
  EXPECT_LT(o.compression_ratio_mean, amt.compression_ratio_mean);
  EXPECT_LT(o.compression_ratio_total, amt.compression_ratio_total);
  std::printf("%zu meshes: edgerunner-opt %zu sub-sequences, meto %zu (%.1f%% fewer); winding kept on %zu\n",
              corpus.meshes.size(), opt_total, meto_total, 100.0 * (1.0 - double(opt_total) / double(meto_total)),
              kept_winding);
}

TEST_F(DevelopmentCorpus, EdgeRunnerOptNeedsFewerSubsequencesThanMetoAndFewerTokensThanAmt) {
  expect_edgerunner_opt_bound(corpus());
}

// Issue 32's claims on real meshes: edgerunner-compact needs fewer tokens a face than BPT
// (pooled), at most 20% of 9 F, round-trips every mesh with every face's winding, and every
// sequence of edgerunner-compact, bpt and deepmesh is accepted by its own grammar.
void expect_compact_below_bpt(const Corpus& corpus) {
  const StatsOptions once{.min_timing_seconds = 0};
  const TokenizerStats compact = measure_tokenizer(TokenizerKind::EdgeRunnerCompact, corpus, once);
  const TokenizerStats bpt = measure_tokenizer(TokenizerKind::Bpt, corpus, once);
  const double compact_per_face = double(compact.tokens_total) / double(compact.faces_total);
  const double bpt_per_face = double(bpt.tokens_total) / double(bpt.faces_total);
  EXPECT_LT(compact_per_face, bpt_per_face);
  EXPECT_LE(compact.compression_ratio_total, 0.20);
  EXPECT_EQ(compact.roundtrip_exact_rate, 1.0) << ::testing::PrintToString(compact.roundtrip_failures);
  ASSERT_TRUE(compact.orientation_preserved_rate);
  EXPECT_EQ(*compact.orientation_preserved_rate, 1.0);
  for (TokenizerKind k : {TokenizerKind::EdgeRunnerCompact, TokenizerKind::Bpt, TokenizerKind::DeepMesh}) {
    MeshEncoder encoder(k);
    Tokens t;
    for (const CorpusMesh& m : corpus.meshes) {
      const QuantizedMesh input = tokenizer_input(k, m.mesh);
      if (input.face_count() == 0) continue;
      encoder.encode(input, t);
      const ValidationResult v = k == TokenizerKind::EdgeRunnerCompact ? validate_compact_sequence(t)
                                                                       : validate_patch_sequence(*patch_code_of(k), t);
      ASSERT_TRUE(v.valid) << tokenizer_name(k) << " " << m.path << ": " << v.reason << " at " << v.error_index;
      ASSERT_EQ(v.faces, input.face_count()) << tokenizer_name(k) << " " << m.path;
    }
  }
  std::printf("%zu meshes: edgerunner-compact %.3f tokens a face (pooled ratio %.4f), bpt %.3f (%.4f)\n", corpus.meshes.size(),
              compact_per_face, compact.compression_ratio_total, bpt_per_face, bpt.compression_ratio_total);
}

TEST_F(DevelopmentCorpus, EdgeRunnerCompactNeedsFewerTokensThanBptAndKeepsEveryWinding) { expect_compact_below_bpt(corpus()); }

// The same on the other corpora (docs/CORPUS2.md: scripts/fetch-corpus.sh --second, --third),
// loaded in helper processes (their files include some that crash assimp). Skipped when absent;
// EDGEBENCH_OTHER_CORPORA=DIR[:DIR...] names others.
double cube_of_extent(const Mesh& m) {
  double lo[3], hi[3];
  bounding_box(m, lo, hi);
  const double e = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  return e * e * e;
}

// orient = "outward" on real assets (issues 16, 34): no closed component is left inside-out (a
// two-sided sheet closes with zero volume) unless the outside sees it from the front, every
// edge-manifold component is consistently wound unless CGAL had to cut the surface to orient
// it or the component went back to the file's winding (the outside saw more of its fronts
// that way), and a mesh that needed nothing comes back untouched, with the same tokens as
// under "keep".
void expect_outward_orientation(const Corpus& corpus) {
  size_t repaired = 0, untouched = 0, restored = 0;
  for (const CorpusMesh& cm : corpus.meshes) {
    Mesh m = cm.mesh.welded;
    const OrientReport r = orient_mesh(m, OrientMode::Outward);
    MeshComponents c;
    mesh_quality(m, &c);
    const double tolerance = 1e-9 * cube_of_extent(m);
    // Inside-out only where the outside clearly sees the component's front (a closed surface
    // that crosses itself, whose volume sign says little).
    const FaceVisibility seen = outside_visibility(m);
    std::vector<uint64_t> front(c.components.size(), 0), back(c.components.size(), 0);
    for (size_t f = 0; f < m.face_count(); ++f) front[c.face_component[f]] += seen.front[f], back[c.face_component[f]] += seen.back[f];
    for (size_t k = 0; k < c.components.size(); ++k)
      if (c.components[k].closed && c.components[k].signed_volume < -tolerance) {
        EXPECT_GT(front[k], back[k]) << cm.path << ": closed component " << k << " is inside-out and seen from behind";
      }
    restored += r.components_restored > 0;
    if (!r.cut_by_cgal && r.components_restored == 0) {
      EXPECT_EQ(r.after.inconsistent_manifold_components, 0u) << cm.path;
    }
    if (r.flipped_faces > 0) {
      ++repaired;
      continue;
    }
    ++untouched;
    ASSERT_EQ(m.faces, cm.mesh.welded.faces) << cm.path;
    PrepareOptions keep, outward;
    outward.orient = OrientMode::Outward;
    EXPECT_EQ(tokenize(TokenizerKind::EdgeRunner, prepare_mesh(cm.mesh.welded, outward)).tokens,
              tokenize(TokenizerKind::EdgeRunner, prepare_mesh(cm.mesh.welded, keep)).tokens) << cm.path;
  }
  EXPECT_GT(repaired, 0u) << "real assets have inside-out and mixed-winding meshes";
  EXPECT_GT(untouched, repaired);
  std::printf("orient outward: %zu meshes repaired, %zu untouched, %zu with a component kept as the file wound it\n",
              repaired, untouched, restored);
}

TEST_F(DevelopmentCorpus, OrientOutwardLeavesNoClosedComponentInsideOut) { expect_outward_orientation(corpus()); }

// What prep writes under an orient mode: the cleaned mesh oriented, normalized, quantized, and
// (outward) closed parts that quantization closed up turned outward.
QuantizedMesh written_mesh(Mesh m, OrientMode mode) {
  if (mode != OrientMode::Keep) orient_mesh(m, mode);
  normalize_mesh(m, 0.95);
  CleanReport merged;
  QuantizedMesh q = quantize_mesh(m, 512, &merged);
  if (mode == OrientMode::Outward && quantization_merged(merged)) turn_closed_components_outward(q);
  return q;
}

Mesh mirrored_x(Mesh m) {
  for (size_t i = 0; i < m.positions.size(); i += 3) m.positions[i] = -m.positions[i];
  return m;
}

// The outcome `orient = "outward"` promises (issue 34), measured on what prep writes with a
// denser ray set than orient's own (96 directions x 48^2 rays): at most 1% of the samples are
// seen mostly from behind from outside (front-facing share < kMostlyBackFacingBelow), and no sample's share drops
// by more than 0.2 from what `keep` writes. On the corpus as it is and on its mirror image
// (x -> -x: every winding reversed, the common handedness slip of a converter).
// A sheet seen as much from the front as from the back (a billboard tree, a flat track) has a
// share of 0.5 give or take the sampling of the rays, so only a share below
// kMostlyBackFacingBelow (0.49) counts as mostly back-facing; the samples in between are
// listed, and the largest difference between orient's own ray set and the dense one is printed.

void expect_outward_faces_the_outside(const Corpus& corpus, const char* name) {
  const VisibilityOptions dense{96, 48};
  for (bool mirror : {false, true}) {
    size_t samples = 0, back_keep = 0, back_outward = 0, below_half = 0, worse = 0;
    double sampling = 0;
    double worst_drop = -1, lowest = 2;
    std::string worst_drop_path, lowest_path;
    std::vector<std::optional<double>> keep(corpus.meshes.size()), outward(corpus.meshes.size()), coarse(corpus.meshes.size());
    tbb::parallel_for(size_t(0), corpus.meshes.size(), [&](size_t i) {
      const Mesh m = mirror ? mirrored_x(corpus.meshes[i].mesh.welded) : corpus.meshes[i].mesh.welded;
      keep[i] = front_facing_share(outside_visibility(dequantize_mesh(written_mesh(m, OrientMode::Keep)), dense));
      const Mesh written = dequantize_mesh(written_mesh(m, OrientMode::Outward));
      outward[i] = front_facing_share(outside_visibility(written, dense));
      coarse[i] = front_facing_share(outside_visibility(written));
    });
    for (size_t i = 0; i < corpus.meshes.size(); ++i) {
      if (!keep[i] || !outward[i]) continue;
      ++samples;
      back_keep += *keep[i] < kMostlyBackFacingBelow;
      back_outward += *outward[i] < kMostlyBackFacingBelow;
      below_half += *outward[i] < 0.5;
      sampling = std::max(sampling, std::fabs(*coarse[i] - *outward[i]));
      if (*outward[i] < 0.5)
        std::printf("  share below 0.5 after outward%s: %s (keep %.4f, outward %.4f)\n", mirror ? " (mirrored)" : "",
                    corpus.meshes[i].path.c_str(), *keep[i], *outward[i]);
      const double drop = *keep[i] - *outward[i];
      worse += drop > 0.2;
      EXPECT_LE(drop, 0.2) << corpus.meshes[i].path << (mirror ? " (mirrored)" : "") << ": keep " << *keep[i] << ", outward " << *outward[i];
      if (drop > worst_drop) worst_drop = drop, worst_drop_path = corpus.meshes[i].path;
      if (*outward[i] < lowest) lowest = *outward[i], lowest_path = corpus.meshes[i].path;
    }
    ASSERT_GT(samples, 100u);
    EXPECT_LE(double(back_outward), 0.01 * double(samples)) << name << (mirror ? " mirrored" : "");
    std::printf("%s%s: %zu samples; mostly back-facing (share < %.2f): keep %zu, outward %zu (below 0.5: %zu); worse "
                "than keep by > 0.2: %zu; largest drop %.3f (%s); lowest share %.4f (%s); ray sets differ by <= %.4f\n",
                name, mirror ? " (mirrored)" : "", samples, kMostlyBackFacingBelow, back_keep, back_outward, below_half, worse,
                worst_drop, worst_drop_path.c_str(), lowest, lowest_path.c_str(), sampling);
  }
}

TEST_F(DevelopmentCorpus, OrientOutwardFacesTheOutsideAndMakesNoSampleWorse) {
  expect_outward_faces_the_outside(corpus(), "development corpus");
}

// Runs `check(corpus, folder)` on each corpus of EDGEBENCH_OTHER_CORPORA (default: the second and third,
// docs/CORPUS2.md) that is present; skips when none is.
template <class Check>
void on_other_corpora(Check check) {
  const char* env = std::getenv("EDGEBENCH_OTHER_CORPORA");
  std::string list = env ? env : std::string(EDGEBENCH_CORPUS) + "2:" + EDGEBENCH_CORPUS + "3";
  IsolationOptions isolation;
  isolation.worker_command = {(fs::path(EDGEBENCH_CLI).parent_path() / "edgebench-load-worker").string()};
  const MeshLoader loader(isolation);
  size_t checked = 0;
  for (size_t begin = 0; begin <= list.size();) {
    const size_t end = std::min(list.find(':', begin), list.size());
    const std::string dir = list.substr(begin, end - begin);
    begin = end + 1;
    if (dir.empty() || !fs::is_directory(dir)) continue;
    CorpusOptions options;
    options.loader = &loader;
    const Corpus c = load_corpus(collect_mesh_files({dir}), options);
    ASSERT_GT(c.meshes.size(), 100u) << dir;
    SCOPED_TRACE(dir);
    check(c, dir);
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "no other corpus present (scripts/fetch-corpus.sh --second / --third)";
}

TEST(OtherCorpora, EdgeRunnerOptNeedsFewerSubsequencesThanMeto) { on_other_corpora([](const Corpus& c, const std::string&) { expect_edgerunner_opt_bound(c); }); }

TEST(OtherCorpora, EdgeRunnerCompactNeedsFewerTokensThanBptAndKeepsEveryWinding) {
  on_other_corpora([](const Corpus& c, const std::string&) { expect_compact_below_bpt(c); });
}

TEST(OtherCorpora, OrientOutwardLeavesNoClosedComponentInsideOut) { on_other_corpora([](const Corpus& c, const std::string&) { expect_outward_orientation(c); }); }

TEST(OtherCorpora, OrientOutwardFacesTheOutsideAndMakesNoSampleWorse) {
  on_other_corpora([](const Corpus& c, const std::string& dir) { expect_outward_faces_the_outside(c, dir.c_str()); });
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
