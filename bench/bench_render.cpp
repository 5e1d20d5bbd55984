// Rendering speed: all 40 views of development-corpus meshes at 512 x 512, 4 spp, all four
// outputs written (edgebench render's own code path), with the time split into tracing,
// shading and image encoding. Meshes are picked by face count: the median ("typical") and the
// 90th percentile of the corpus.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "edgebench/metrics/corpus.h"
#include "edgebench/render/batch.h"

namespace {
using namespace edgebench;

const std::vector<std::pair<size_t, std::string>>& meshes_by_faces() {
  static const auto list = [] {
    std::vector<std::pair<size_t, std::string>> out;
    const char* env = std::getenv("EDGEBENCH_CORPUS");
    const std::string dir = env ? env : EDGEBENCH_CORPUS;
    if (!std::filesystem::is_directory(dir)) return out;
    for (const auto& m : load_corpus(collect_mesh_files({dir}), CorpusOptions{}).meshes) out.emplace_back(m.mesh.quantized.face_count(), m.path);
    std::sort(out.begin(), out.end());
    return out;
  }();
  return list;
}

void BM_Render40Views(benchmark::State& state) {
  const auto& list = meshes_by_faces();
  if (list.empty()) return state.SkipWithError("no corpus (scripts/fetch-corpus.sh)");
  const auto& [faces, path] = list[std::min(list.size() - 1, list.size() * size_t(state.range(0)) / 100)];
  render::RenderBatchOptions o;
  o.input = path;
  o.out = (std::filesystem::temp_directory_path() / "edgebench-bench-render").string();
  o.quiet = true;
  double visibility = 0, shade = 0, encode = 0;
  for (auto _ : state) {
    const render::RenderBatchSummary s = render::render_batch(o);
    if (s.objects != 1 || s.views != 40) return state.SkipWithError(("cannot render " + path).c_str());
    visibility += s.visibility_s, shade += s.shade_s, encode += s.encode_s;
  }
  const double n = double(state.iterations());
  state.counters["faces"] = double(faces);
  state.counters["visibility_cpu_s"] = visibility / n;
  state.counters["shade_cpu_s"] = shade / n;
  state.counters["encode_cpu_s"] = encode / n;
  state.SetLabel(std::filesystem::path(path).filename().string());
  std::filesystem::remove_all(o.out);
}
BENCHMARK(BM_Render40Views)->Arg(50)->Arg(90)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

}  // namespace

BENCHMARK_MAIN();
