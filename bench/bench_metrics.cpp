// Metric speed (docs/BENCHMARKS.md): ndc100k Chamfer, 100k x 100k points, both directions, plus
// normal consistency and F-score, on samples of two close surfaces (spheres of different
// tessellation); and Chamfer's worst placements: two 400k-point samples of a tetrahedron,
// overlapping and then one copy moved 1 unit (beside an edge, facing a face) or 100 units away,
// in process CPU time (both directions run on all cores); and two nested spheres, the inner
// one's queries nearly equidistant from the outer (the case that stays slow).
// Run: build/bin/bench_metrics [--benchmark_filter='Apart|Nested']
#include <benchmark/benchmark.h>

#include <algorithm>

#include "edgebench/core/quantize.h"
#include "edgebench/core/sample.h"
#include "edgebench/core/similarity.h"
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

// Arg: 0 overlapping, 1 x + 1 (queries over an edge), 2 -(1, 1, 1) / sqrt 3 (a face facing a
// face 1 unit away), 3 z + 1, 4 x + 100.
void BM_Chamfer400kTetrahedraApart(benchmark::State& state) {
  static const std::vector<float> a = sample_surface(testing::tetrahedron(), 400000, 1),
                                  copy = sample_surface(testing::tetrahedron(), 400000, 2);
  const double offsets[5][3] = {{0, 0, 0}, {1, 0, 0}, {-0.57735, -0.57735, -0.57735}, {0, 0, 1}, {100, 0, 0}};
  const double* o = offsets[state.range(0)];
  std::vector<float> b = copy;
  apply_map(Similarity{{-o[0], -o[1], -o[2]}, 1}, b, 6);
  ChamferPreset p = *find_chamfer_preset("mav2");  // no edge metrics: nearest neighbours and their terms
  p.points = 400000;
  for (auto _ : state) benchmark::DoNotOptimize(compare_point_clouds(a, b, p).chamfer);
}

// Arg: the second sphere's scale in percent, about the common centre: 100 overlapping; below,
// its queries lie inside the first, nearly as far from all of it the nearer the centre.
void BM_Chamfer400kSpheresNested(benchmark::State& state) {
  static const Mesh sphere = dequantize_mesh(testing::lattice_sphere(80, 160));
  static const std::vector<float> a = sample_surface(sphere, 400000, 1), copy = sample_surface(sphere, 400000, 2);
  std::vector<float> b = copy;
  apply_map(Similarity{{0, 0, 0}, double(state.range(0)) / 100}, b, 6);
  ChamferPreset p = *find_chamfer_preset("mav2");
  p.points = 400000;
  for (auto _ : state) benchmark::DoNotOptimize(compare_point_clouds(a, b, p).chamfer);
}

BENCHMARK(BM_Ndc100kChamferNormalsFscore)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Ndc100kWithEdgeMetrics)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Sample100k)->Unit(benchmark::kMillisecond)->UseRealTime();
// One Chamfer a repetition, in the process's CPU time; median, min and max over the repetitions.
void once_per_repetition(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(1)->Repetitions(7)->ReportAggregatesOnly(true);
  b->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
  b->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}
BENCHMARK(BM_Chamfer400kTetrahedraApart)->DenseRange(0, 4)->Apply(once_per_repetition);
BENCHMARK(BM_Chamfer400kSpheresNested)->Arg(100)->Arg(50)->Arg(10)->Arg(1)->Apply(once_per_repetition);

}  // namespace
}  // namespace edgebench

BENCHMARK_MAIN();
