// edgebench's meto-mode encoder and EdgeRunner decoder against the public EdgeRunner release's
// C++ engine (meto's Engine_LR_ABSCO), side by side in one process, one thread, on the same
// prepared meshes. Built only when CMake is given a checkout of the release
// (-DEDGEBENCH_METO_RELEASE=/path/to/EdgeRunner): bench/bench_tokenizer_release.sh does that and
// skips cleanly without one. Nothing of the release is copied here: its header is included
// from the user's checkout.
//
// Before timing, every mesh is encoded by the release in a child process (the release can loop
// forever on some inconsistently wound meshes; such meshes, and any whose tokens differ from
// ours, are reported and left out of the timing).
//
// Usage: bench_tokenizer_release [CORPUS_DIR] [PASSES]   (default: the development corpus, 11)
//        bench_tokenizer_release --ties N   (no timing: N generated meshes whose face centroids
//        tie, within components and across them, checked against the release; exit 1 if any differ)
// Times are the thread's CPU time per pass over the corpus: median (min - max) over the passes;
// the ratio is of the medians, and its range pairs each pass's two sides.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <meto/engine_lr_absco.h>
#include <string>
#include <vector>

#include "edgebench/load/load_isolated.h"
#include "edgebench/metrics/corpus.h"
#include "edgebench/tokenizer/token_file.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "test_meshes.h"
#include "thread_cpu_time.h"

namespace eb = edgebench;

namespace {

struct ReleaseInput {
  std::vector<std::vector<float>> vertices;
  std::vector<std::vector<int>> triangles;
};

// Bin centres in [-1, 1]: the release quantizes them back to the same bins.
ReleaseInput release_input(const eb::QuantizedMesh& m) {
  ReleaseInput in;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    std::vector<float> p(3);
    for (int a = 0; a < 3; ++a) p[a] = float((float(m.coords[3 * v + a]) + 0.5) / m.bins * 2 - 1);
    in.vertices.push_back(p);
  }
  for (size_t f = 0; f < m.face_count(); ++f)
    in.triangles.push_back({int(m.faces[3 * f]), int(m.faces[3 * f + 1]), int(m.faces[3 * f + 2])});
  return in;
}

// 0: the release's tokens equal `expected`; 1: they differ; 2: it did not finish in 5 s.
int check_in_child(const ReleaseInput& in, const eb::Tokens& expected) {
  const pid_t pid = fork();
  if (pid == 0) {
    Engine_LR_ABSCO engine(eb::token::kDefaultBins, false);
    const auto tokens = std::get<0>(engine.encode(in.vertices, in.triangles));
    _exit(std::vector<int32_t>(tokens.begin(), tokens.end()) == expected ? 0 : 1);
  }
  for (int waited_ms = 0; waited_ms < 5000; waited_ms += 1) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    usleep(1000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return 2;
}

using edgebench::bench::thread_cpu_seconds;  // one thread runs everything

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// A mesh of 2-5 copies of one grid patch (3-8 cells a side, at most 4 bins a cell), each shifted
// by 0-2 cells along x and y, some copies double-sided (every face again, reversed): face
// centroids tie across copies (at their first faces too when two shifts are equal) and inside
// a double-sided copy, the cases where the order among equal keys is meto's std::sort's own.
eb::QuantizedMesh tie_mesh(std::mt19937& rng) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int nx = pick(3, 8), ny = pick(3, 8), step = pick(1, 4), copies = pick(2, 5);
  eb::QuantizedMesh m;
  m.bins = eb::token::kDefaultBins;
  for (int k = 0; k < copies; ++k) {
    const int dx = pick(0, 2) * step, dy = pick(0, 2) * step, z = pick(0, 1) * step;
    const bool both_sides = pick(0, 3) == 0;
    const uint32_t base = uint32_t(m.vertex_count());
    for (int y = 0; y <= ny; ++y)
      for (int x = 0; x <= nx; ++x) m.coords.insert(m.coords.end(), {uint16_t(x * step + dx), uint16_t(y * step + dy), uint16_t(z)});
    auto id = [&](int x, int y) { return base + uint32_t(y * (nx + 1) + x); };
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        m.faces.insert(m.faces.end(), {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y), id(x + 1, y + 1), id(x, y + 1)});
        if (both_sides)
          m.faces.insert(m.faces.end(), {id(x, y), id(x + 1, y + 1), id(x + 1, y), id(x, y), id(x, y + 1), id(x + 1, y + 1)});
      }
  }
  return m;
}

// A flat pillow (testing::flat_pillow): closed, manifold, and every top face ties with the
// bottom face under it in one component.
eb::QuantizedMesh pillow_mesh(std::mt19937& rng) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int n = pick(3, 8), step = pick(5, 8);
  return eb::testing::flat_pillow(n, step, 0, eb::token::kDefaultBins);
}

int check_ties(int count) {
  std::mt19937 rng(2026);
  eb::HalfEdgeEncoder meto(eb::TraversalPolicy::meto());
  int differ = 0, hang = 0;
  for (int i = 0; i < count; ++i) {
    const eb::QuantizedMesh m = i % 2 ? pillow_mesh(rng) : tie_mesh(rng);
    eb::Tokens t;
    meto.encode(m, t);
    const int verdict = check_in_child(release_input(m), eb::to_raw_ids(eb::TokenizerKind::Meto, t));
    differ += verdict == 1, hang += verdict == 2;
    if (verdict == 1) std::fprintf(stderr, "tokens differ: generated mesh %d (%zu faces)\n", i, m.face_count());
  }
  std::printf("%d generated meshes with equal centroids: %d differ, %d do not finish in the release\n", count, differ, hang);
  return differ == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::string(argv[1]) == "--ties") return check_ties(std::max(1, std::atoi(argv[2])));
  const std::string dir = argc > 1 ? argv[1] : EDGEBENCH_CORPUS;
  const int passes = argc > 2 ? std::max(1, std::atoi(argv[2])) : 11;
  if (!std::filesystem::is_directory(dir)) {
    std::fprintf(stderr, "corpus %s missing: run scripts/fetch-corpus.sh\n", dir.c_str());
    return 1;
  }
  eb::IsolationOptions isolation;  // other corpora hold files that crash assimp in process
  isolation.worker_command = {(std::filesystem::path(argv[0]).parent_path() / "edgebench-load-worker").string()};
  const eb::MeshLoader loader(isolation);
  eb::CorpusOptions options;
  options.loader = &loader;
  const eb::Corpus corpus = eb::load_corpus(eb::collect_mesh_files({dir}), options);

  std::vector<const eb::QuantizedMesh*> meshes;
  std::vector<std::string> paths;
  std::vector<ReleaseInput> inputs;
  std::vector<eb::Tokens> ours, release_tokens;
  size_t differ = 0, hang = 0, faces = 0;
  eb::HalfEdgeEncoder meto(eb::TraversalPolicy::meto());
  for (const auto& cm : corpus.meshes) {
    eb::Tokens t;
    meto.encode(cm.mesh.quantized, t);
    ReleaseInput in = release_input(cm.mesh.quantized);
    const eb::Tokens raw = eb::to_raw_ids(eb::TokenizerKind::Meto, t);
    const int verdict = check_in_child(in, raw);
    if (verdict != 0) {
      (verdict == 1 ? differ : hang) += 1;
      std::fprintf(stderr, "left out (%s): %s\n", verdict == 1 ? "tokens differ" : "release does not finish",
                   cm.path.c_str());
      continue;
    }
    meshes.push_back(&cm.mesh.quantized);
    paths.push_back(cm.path);
    faces += cm.mesh.quantized.face_count();
    inputs.push_back(std::move(in));
    release_tokens.emplace_back(raw.begin(), raw.end());
    ours.push_back(std::move(t));
  }
  std::printf("corpus %s: %zu meshes, %zu faces timed (%zu left out: %zu differ, %zu do not finish in the release)\n",
              dir.c_str(), meshes.size(), faces, differ + hang, differ, hang);

  Engine_LR_ABSCO engine(eb::token::kDefaultBins, false);
  std::vector<double> our_enc, rel_enc, our_dec, rel_dec;
  eb::Tokens scratch;
  size_t sink = 0;
  for (int p = 0; p < passes; ++p) {  // interleaved, so drifts of a shared machine hit both
    our_enc.push_back(thread_cpu_seconds([&] {
      for (const auto* m : meshes) sink += meto.encode(*m, scratch);
    }));
    rel_enc.push_back(thread_cpu_seconds([&] {
      for (const auto& in : inputs) sink += std::get<0>(engine.encode(in.vertices, in.triangles)).size();
    }));
    our_dec.push_back(thread_cpu_seconds([&] {
      for (const auto& t : ours) sink += eb::decode_edgerunner(t).mesh.faces.size();
    }));
    rel_dec.push_back(thread_cpu_seconds([&] {
      for (const auto& t : release_tokens)
        sink += std::get<1>(engine.decode(t)).size();  // by value, as the release takes it
    }));
  }
  // Where the ratio is lowest, and where most of our time goes: per-mesh times, best of 3 each.
  struct MeshTime {
    double ratio, ours_s;
    size_t index;
  };
  std::vector<MeshTime> per_mesh;
  for (size_t i = 0; i < meshes.size(); ++i) {
    double ours_s = 1e9, release_s = 1e9;
    for (int k = 0; k < 3; ++k) {
      ours_s = std::min(ours_s, thread_cpu_seconds([&] { sink += meto.encode(*meshes[i], scratch); }));
      release_s = std::min(release_s, thread_cpu_seconds([&] {
        sink += std::get<0>(engine.encode(inputs[i].vertices, inputs[i].triangles)).size();
      }));
    }
    per_mesh.push_back({release_s / ours_s, ours_s, i});
  }
  auto report = [&](const char* title) {
    std::printf("%s\n", title);
    for (size_t k = 0; k < std::min<size_t>(3, per_mesh.size()); ++k)
      std::printf("  %.1fx  %.3f ms  %zu faces  %s\n", per_mesh[k].ratio, 1e3 * per_mesh[k].ours_s,
                  meshes[per_mesh[k].index]->face_count(), paths[per_mesh[k].index].c_str());
  };
  std::sort(per_mesh.begin(), per_mesh.end(), [](const MeshTime& a, const MeshTime& b) { return a.ratio < b.ratio; });
  report("lowest encode ratios (per mesh, best of 3):");
  std::sort(per_mesh.begin(), per_mesh.end(), [](const MeshTime& a, const MeshTime& b) { return a.ours_s > b.ours_s; });
  report("meshes taking most of edgebench's encode time:");
  auto row = [&](const char* what, const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> paired(a.size());
    for (size_t p = 0; p < a.size(); ++p) paired[p] = b[p] / a[p];
    std::printf("%-7s edgebench %8.2f ms (%.2f-%.2f; %6.2f M faces/s)  release %8.2f ms (%.2f-%.2f; %5.2f M faces/s)  "
                "ratio %.1fx (pass by pass %.1f-%.1fx)\n",
                what, 1e3 * median(a), 1e3 * *std::min_element(a.begin(), a.end()), 1e3 * *std::max_element(a.begin(), a.end()),
                faces / median(a) / 1e6, 1e3 * median(b), 1e3 * *std::min_element(b.begin(), b.end()),
                1e3 * *std::max_element(b.begin(), b.end()), faces / median(b) / 1e6, median(b) / median(a),
                *std::min_element(paired.begin(), paired.end()), *std::max_element(paired.begin(), paired.end()));
  };
  std::printf("CPU time per pass, median (min-max) of %d interleaved passes, one thread:\n", passes);
  row("encode", our_enc, rel_enc);
  row("decode", our_dec, rel_dec);
  return sink == 0 ? 1 : 0;
}
