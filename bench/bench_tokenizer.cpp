// Tokenizer and preparation speed (docs/BENCHMARKS.md). Corpus benchmarks encode or decode every
// development corpus mesh once per iteration on one thread, meshes already loaded and quantized
// (the orientation ones: cleaned, before orient).
// Run: build/bin/bench_tokenizer [--benchmark_filter=...]   (EDGEBENCH_CORPUS overrides the corpus)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstdlib>
#include <filesystem>

#include "edgebench/load/load.h"
#include "edgebench/core/orient.h"
#include "edgebench/core/outside_visibility.h"
#include "edgebench/core/surface_hausdorff.h"
#include "edgebench/metrics/corpus.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"
#include "thread_cpu_time.h"

namespace edgebench {
namespace {

const Corpus& corpus() {
  static const Corpus c = [] {
    const char* env = std::getenv("EDGEBENCH_CORPUS");
    const std::string dir = env ? env : EDGEBENCH_CORPUS;
    if (!std::filesystem::is_directory(dir)) return Corpus{};
    return load_corpus(collect_mesh_files({dir}), CorpusOptions{});
  }();
  return c;
}

size_t corpus_faces() {
  size_t f = 0;
  for (const auto& m : corpus().meshes) f += m.mesh.quantized.face_count();
  return f;
}

void set_rates(benchmark::State& state, size_t meshes, size_t faces) {
  state.SetItemsProcessed(int64_t(state.iterations() * faces));
  state.counters["faces_per_s"] = benchmark::Counter(double(faces), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["meshes_per_s"] = benchmark::Counter(double(meshes), benchmark::Counter::kIsIterationInvariantRate);
}

template <typename Encoder>
void encode_corpus(benchmark::State& state, Encoder encoder) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  Tokens tokens;
  for (auto _ : state)
    for (const auto& m : corpus().meshes) {
      encoder.encode(m.mesh.quantized, tokens);
      benchmark::DoNotOptimize(tokens.data());
    }
  set_rates(state, corpus().meshes.size(), corpus_faces());
}

void BM_EdgeRunnerEncodeCorpus(benchmark::State& state) { encode_corpus(state, HalfEdgeEncoder(TraversalPolicy::edgerunner())); }
void BM_MetoEncodeCorpus(benchmark::State& state) { encode_corpus(state, HalfEdgeEncoder(TraversalPolicy::meto())); }
void BM_EdgeRunnerOptEncodeCorpus(benchmark::State& state) { encode_corpus(state, OptimizedEncoder()); }

void BM_EdgeRunnerDecodeCorpus(benchmark::State& state) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  HalfEdgeEncoder encoder;
  std::vector<Tokens> sequences(corpus().meshes.size());
  for (size_t i = 0; i < sequences.size(); ++i) encoder.encode(corpus().meshes[i].mesh.quantized, sequences[i]);
  for (auto _ : state)
    for (const auto& t : sequences) {
      DecodeResult d = decode_edgerunner(t);
      benchmark::DoNotOptimize(d.mesh.faces.data());
    }
  set_rates(state, sequences.size(), corpus_faces());
}

void BM_AmtEncodeCorpus(benchmark::State& state) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  std::vector<QuantizedMesh> meshes;
  size_t faces = 0;
  for (const auto& m : corpus().meshes) faces += meshes.emplace_back(amt_prepare(m.mesh.welded)).face_count();
  Tokens tokens;
  for (auto _ : state)
    for (const auto& m : meshes) {
      amt_encode(m, tokens);
      benchmark::DoNotOptimize(tokens.data());
    }
  set_rates(state, meshes.size(), faces);
}

void BM_NaiveEncodeCorpus(benchmark::State& state) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  Tokens tokens;
  for (auto _ : state)
    for (const auto& m : corpus().meshes) {
      naive_encode(m.mesh.quantized, tokens);
      benchmark::DoNotOptimize(tokens.data());
    }
  set_rates(state, corpus().meshes.size(), corpus_faces());
}

// Preparation (weld, clean, normalize, quantize) plus edgerunner encoding from the raw loaded
// arrays: what one `edgebench.tokenize` call from Python does (bench/bench_python.py).
void BM_PrepareAndEncodeCorpus(benchmark::State& state) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  std::vector<Mesh> raw;
  for (const auto& m : corpus().meshes) raw.push_back(load_mesh(m.path, {.keep_attributes = false}));
  HalfEdgeEncoder encoder;
  Tokens tokens;
  for (auto _ : state)
    for (const Mesh& m : raw) {
      encoder.encode(prepare_mesh(m).quantized, tokens);
      benchmark::DoNotOptimize(tokens.data());
    }
  set_rates(state, raw.size(), corpus_faces());
}

void BM_PrepareAndEncodeGrid1000(benchmark::State& state) {
  const Mesh grid = dequantize_mesh(testing::grid(20, 25, 512));  // 1,000 faces
  HalfEdgeEncoder encoder;
  Tokens tokens;
  for (auto _ : state) {
    encoder.encode(prepare_mesh(grid).quantized, tokens);
    benchmark::DoNotOptimize(tokens.data());
  }
  set_rates(state, 1, grid.face_count());
}

// AMT on growing grids: faces_per_s stays flat if the traversal is linear.
void BM_AmtEncodeGrid(benchmark::State& state) {
  // Stacked 128-bin grid layers of at most ~20k faces each, so AMT's quantization keeps them.
  const int faces = int(state.range(0)), layers = (faces + 19999) / 20000;
  const int n = int(std::sqrt(faces / (2.0 * layers)));
  QuantizedMesh stack = testing::grid(n, n, kAmtBins);
  for (int l = 1; l < layers; ++l) testing::append(stack, testing::grid(n, n, kAmtBins), 8 * l);
  const QuantizedMesh grid = amt_prepare(dequantize_mesh(stack));
  Tokens tokens;
  for (auto _ : state) {
    amt_encode(grid, tokens);
    benchmark::DoNotOptimize(tokens.data());
  }
  set_rates(state, 1, grid.face_count());
  state.counters["faces"] = double(grid.face_count());
}

// The fixed cost of one call: meto on a 2 x n grid (2n faces).
void BM_MetoEncodeSmallGrid(benchmark::State& state) {
  const QuantizedMesh m = testing::grid(int(state.range(0)), 1, 512);
  HalfEdgeEncoder encoder(TraversalPolicy::meto());
  Tokens tokens;
  for (auto _ : state) {
    encoder.encode(m, tokens);
    benchmark::DoNotOptimize(tokens.data());
  }
  set_rates(state, 1, m.face_count());
}

// prep's orient stage: the outside visibility alone, and orient_mesh under each mode (keep
// measures the visibility only; outward also acts on it).
void BM_OutsideVisibilityCorpus(benchmark::State& state) {
  for (auto _ : state)
    for (const auto& m : corpus().meshes) benchmark::DoNotOptimize(outside_visibility(m.mesh.welded).rays);
  set_rates(state, corpus().meshes.size(), corpus_faces());
}

void BM_OrientCorpus(benchmark::State& state) {
  const OrientMode mode = OrientMode(state.range(0));
  for (auto _ : state)
    for (const auto& m : corpus().meshes) {
      Mesh copy = m.mesh.welded;
      benchmark::DoNotOptimize(orient_mesh(copy, mode).flipped_faces);
    }
  set_rates(state, corpus().meshes.size(), corpus_faces());
  state.SetLabel(std::string(orient_mode_name(mode)));
}

// The near-duplicate distance on what dedupe compares: each corpus mesh against itself moved by
// 0.4 bins along x (in bins: quantized coordinates), the threshold of prep's dedupe.
void BM_SurfaceHausdorffCorpus(benchmark::State& state) {
  std::vector<std::pair<Mesh, Mesh>> pairs;
  for (const auto& m : corpus().meshes) {
    Mesh a;
    a.positions.assign(m.mesh.quantized.coords.begin(), m.mesh.quantized.coords.end());
    a.faces = m.mesh.quantized.faces;
    Mesh b = a;
    for (size_t i = 0; i < b.positions.size(); i += 3) b.positions[i] += 0.4f;
    pairs.emplace_back(std::move(a), std::move(b));
  }
  HausdorffOptions o;
  o.stop_above = 1.5, o.good_enough = 0.75;
  for (auto _ : state)
    for (const auto& [a, b] : pairs) benchmark::DoNotOptimize(surface_hausdorff(a, b, o).upper);
  set_rates(state, corpus().meshes.size(), corpus_faces());
}


// The tokenizers with inputs of their own (AMT, BPT, DeepMesh) or fixed bins (edgerunner-compact:
// 128), on those inputs, and the edgerunner walk on the same 128-bin meshes compact walks.
const std::vector<QuantizedMesh>& inputs_of(TokenizerKind kind) {
  static std::map<TokenizerKind, std::vector<QuantizedMesh>> cache;
  auto [it, fresh] = cache.try_emplace(kind);
  if (fresh)
    for (const auto& m : corpus().meshes) it->second.push_back(tokenizer_input(kind, m.mesh));
  return it->second;
}

template <typename Encode>
void encode_inputs(benchmark::State& state, TokenizerKind kind, Encode encode) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  const auto& meshes = inputs_of(kind);
  size_t faces = 0;
  for (const auto& m : meshes) faces += m.face_count();
  Tokens tokens;
  for (auto _ : state)
    for (const auto& m : meshes) {
      encode(m, tokens);
      benchmark::DoNotOptimize(tokens.data());
    }
  set_rates(state, meshes.size(), faces);
}

void BM_EdgeRunnerEncodeCorpusAt128(benchmark::State& state) {
  HalfEdgeEncoder e;
  encode_inputs(state, TokenizerKind::EdgeRunnerCompact, [&](const QuantizedMesh& m, Tokens& t) { e.encode(m, t); });
}
void BM_CompactEncodeCorpus(benchmark::State& state) {
  CompactEncoder e;
  encode_inputs(state, TokenizerKind::EdgeRunnerCompact, [&](const QuantizedMesh& m, Tokens& t) { e.encode(m, t); });
}
void BM_BptEncodeCorpus(benchmark::State& state) {
  encode_inputs(state, TokenizerKind::Bpt, [](const QuantizedMesh& m, Tokens& t) { patch_encode(bpt_code(), m, t); });
}
void BM_DeepMeshEncodeCorpus(benchmark::State& state) {
  encode_inputs(state, TokenizerKind::DeepMesh, [](const QuantizedMesh& m, Tokens& t) { patch_encode(deepmesh_code(), m, t); });
}

// edgerunner-compact's encoder against edgerunner's, passes over the corpus interleaved (a
// drifting machine slows both alike; this VM drifts by 40% within minutes): the counters are
// the median, min and max over 21 pairs of edgerunner's pass time over compact's (above 1:
// compact is faster). Twice: edgerunner on the same 128-bin meshes compact walks, and on its
// own 512-bin input (what each tokenizer encodes in use). Thread CPU time.
template <typename Encode>
double pass_seconds(const std::vector<const QuantizedMesh*>& meshes, Encode encode) {
  return bench::thread_cpu_seconds([&] {
    for (const QuantizedMesh* m : meshes) encode(*m);
  });
}
void BM_CompactOverEdgeRunnerPaired(benchmark::State& state) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  std::vector<const QuantizedMesh*> at128, own;
  for (const auto& m : inputs_of(TokenizerKind::EdgeRunnerCompact)) at128.push_back(&m);
  for (const auto& m : corpus().meshes) own.push_back(&m.mesh.quantized);
  CompactEncoder compact;
  HalfEdgeEncoder edgerunner;
  Tokens tokens;
  std::vector<double> same, each;
  for (auto _ : state)
    for (int pair = 0; pair < 21; ++pair) {  // compact first in even pairs, last in odd ones
      double c = 0;
      auto run_compact = [&] { c = pass_seconds(at128, [&](const QuantizedMesh& m) { compact.encode(m, tokens); }); };
      if (pair % 2 == 0) run_compact();
      const double e128 = pass_seconds(at128, [&](const QuantizedMesh& m) { edgerunner.encode(m, tokens); });
      const double e512 = pass_seconds(own, [&](const QuantizedMesh& m) { edgerunner.encode(m, tokens); });
      if (pair % 2 == 1) run_compact();
      same.push_back(e128 / c), each.push_back(e512 / c);
    }
  for (auto* v : {&same, &each}) std::sort(v->begin(), v->end());
  state.counters["same_meshes_median"] = same[same.size() / 2];
  state.counters["same_meshes_min"] = same.front();
  state.counters["same_meshes_max"] = same.back();
  state.counters["own_inputs_median"] = each[each.size() / 2];
  state.counters["own_inputs_min"] = each.front();
  state.counters["own_inputs_max"] = each.back();
}

void BM_CompactDecodeCorpus(benchmark::State& state) {
  if (corpus().meshes.empty()) return state.SkipWithError("corpus missing: run scripts/fetch-corpus.sh");
  CompactEncoder encoder;
  const auto& meshes = inputs_of(TokenizerKind::EdgeRunnerCompact);
  std::vector<Tokens> sequences(meshes.size());
  size_t faces = 0;
  for (size_t i = 0; i < meshes.size(); ++i) encoder.encode(meshes[i], sequences[i]), faces += meshes[i].face_count();
  for (auto _ : state)
    for (const auto& t : sequences) {
      DecodeResult d = compact_decode(t);
      benchmark::DoNotOptimize(d.mesh.faces.data());
    }
  set_rates(state, sequences.size(), faces);
}

// CPU time of one pass over the corpus a repetition; median, min and max over 11.
void eleven_passes(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(1)->Repetitions(11)->ReportAggregatesOnly(true);
  b->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
  b->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

BENCHMARK(BM_EdgeRunnerEncodeCorpusAt128)->Apply(eleven_passes);
BENCHMARK(BM_CompactEncodeCorpus)->Apply(eleven_passes);
BENCHMARK(BM_CompactOverEdgeRunnerPaired)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_BptEncodeCorpus)->Apply(eleven_passes);
BENCHMARK(BM_DeepMeshEncodeCorpus)->Apply(eleven_passes);
BENCHMARK(BM_CompactDecodeCorpus)->Apply(eleven_passes);
BENCHMARK(BM_OutsideVisibilityCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrientCorpus)->Arg(int(OrientMode::Keep))->Arg(int(OrientMode::Outward))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfaceHausdorffCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EdgeRunnerEncodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MetoEncodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EdgeRunnerOptEncodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EdgeRunnerDecodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmtEncodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NaiveEncodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrepareAndEncodeCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrepareAndEncodeGrid1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MetoEncodeSmallGrid)->Arg(1)->Arg(16)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AmtEncodeGrid)->Arg(1000)->Arg(4000)->Arg(16000)->Arg(64000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace edgebench

BENCHMARK_MAIN();
