// Metric speed (docs/BENCHMARKS.md): ndc100k Chamfer, 100k x 100k points, both directions, plus
// normal consistency and F-score, on samples of two close surfaces (spheres of different tessellation).
// Run: build/bin/bench_metrics
#include <benchmark/benchmark.h>

#include "edgebench/core/quantize.h"
#include "edgebench/core/sample.h"
#include "edgebench/metrics/geometry.h"
#include "test_meshes.h"

namespace edgebench {
namespace {

struct Clouds {
  std::vector<float> a, b;
};

const Clouds& clouds() {
  static const Clouds c = [] {
    // A prediction and a reference that differ a little, as in an evaluation.
    Mesh a = dequantize_mesh(testing::lattice_sphere(40, 60)), b = dequantize_mesh(testing::lattice_sphere(12, 18));
    const Similarity frame = box_map(b, 0.5);  // both in the reference's unit box, as a preset would
    apply_map(frame, a.positions, 3);
    apply_map(frame, b.positions, 3);
    return Clouds{sample_surface(a, 100000, 1), sample_surface(b, 100000, 2)};
  }();
  return c;
}

void BM_Ndc100kChamferNormalsFscore(benchmark::State& state) {
  ChamferPreset p = *find_chamfer_preset("ndc100k");
  p.edges = false;
  for (auto _ : state) benchmark::DoNotOptimize(compare_point_clouds(clouds().a, clouds().b, p).chamfer);
}

void BM_Ndc100kWithEdgeMetrics(benchmark::State& state) {
  const ChamferPreset& p = *find_chamfer_preset("ndc100k");
  for (auto _ : state) benchmark::DoNotOptimize(compare_point_clouds(clouds().a, clouds().b, p).chamfer);
}

void BM_Sample100k(benchmark::State& state) {
  const Mesh m = dequantize_mesh(testing::lattice_sphere(40, 60));
  for (auto _ : state) benchmark::DoNotOptimize(sample_surface(m, 100000, 3).data());
}

BENCHMARK(BM_Ndc100kChamferNormalsFscore)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Ndc100kWithEdgeMetrics)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Sample100k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace edgebench

BENCHMARK_MAIN();
