// The cost of loading in helper processes: every corpus file loaded one after another, in this
// process and through one edgebench-load-worker helper (the binary beside this one).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "edgebench/batch/inputs.h"
#include "edgebench/load/load.h"
#include "edgebench/load/load_isolated.h"

namespace {
using namespace edgebench;

const std::vector<std::string>& corpus_files() {
  static const auto files = [] {
    const char* env = std::getenv("EDGEBENCH_CORPUS");
    const std::string dir = env ? env : EDGEBENCH_CORPUS;
    return std::filesystem::is_directory(dir) ? list_mesh_files(dir) : std::vector<std::string>{};
  }();
  return files;
}

void load_all(benchmark::State& state, const MeshLoader& loader) {
  if (corpus_files().empty()) return state.SkipWithError("no corpus (scripts/fetch-corpus.sh)");
  size_t faces = 0;
  for (auto _ : state) {
    faces = 0;
    for (const std::string& f : corpus_files()) {
      try {
        faces += loader.load(f, {.keep_attributes = false}).face_count();
      } catch (const MeshError&) {
      }
    }
  }
  state.counters["files"] = double(corpus_files().size());
  state.counters["faces"] = double(faces);
  state.counters["files_per_s"] = benchmark::Counter(double(corpus_files().size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_LoadCorpusInProcess(benchmark::State& state) { load_all(state, MeshLoader()); }

void BM_LoadCorpusIsolated(benchmark::State& state) {
  IsolationOptions o;
  o.worker_command = {(std::filesystem::read_symlink("/proc/self/exe").parent_path() / "edgebench-load-worker").string()};
  load_all(state, MeshLoader(o));
}

BENCHMARK(BM_LoadCorpusInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_LoadCorpusIsolated)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
