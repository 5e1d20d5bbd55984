#include "edgebench/metrics/input_quality.h"

#include <cstdio>

#include <tbb/parallel_for.h>

#include <optional>
#include <vector>

#include "edgebench/core/outside_visibility.h"
#include "edgebench/core/topology.h"

namespace edgebench {

InputQuality input_quality(const Corpus& corpus) {
  InputQuality q;
  std::vector<std::optional<double>> front(corpus.meshes.size());
  tbb::parallel_for(size_t(0), corpus.meshes.size(),
                    [&](size_t i) { front[i] = front_facing_share(outside_visibility(corpus.meshes[i].mesh.welded)); });
  for (const std::optional<double>& share : front) {
    if (!share) continue;
    ++q.seen;
    q.mostly_back_facing += *share < kMostlyBackFacingBelow;
    q.front_share_sum += *share;
  }
  for (const CorpusMesh& m : corpus.meshes) {
    const MeshQuality t = mesh_quality(m.mesh.welded);
    ++q.meshes;
    q.watertight += t.watertight;
    q.with_closed += t.closed_components > 0;
    q.outward += t.closed_components > 0 && t.outward_closed_components == t.closed_components;
    q.consistent += t.inconsistent_edges == 0;
    q.non_manifold += t.non_manifold_edges > 0 || t.non_manifold_vertices > 0;
  }
  return q;
}

nlohmann::json input_quality_json(const InputQuality& q) {
  auto share = [&](size_t n, size_t of) { return of ? nlohmann::json(double(n) / double(of)) : nlohmann::json(nullptr); };
  return {{"meshes", q.meshes},
          {"watertight", q.watertight},
          {"with_closed_component", q.with_closed},
          {"outward", q.outward},
          {"consistent", q.consistent},
          {"non_manifold", q.non_manifold},
          {"watertight_share", share(q.watertight, q.meshes)},
          {"outward_share_of_with_closed", share(q.outward, q.with_closed)},
          {"consistent_share", share(q.consistent, q.meshes)},
          {"non_manifold_share", share(q.non_manifold, q.meshes)},
          {"seen_from_outside", q.seen},
          {"mostly_back_facing", q.mostly_back_facing},
          {"mostly_back_facing_share", share(q.mostly_back_facing, q.seen)},
          {"mean_front_facing_share", q.seen ? nlohmann::json(q.front_share_sum / double(q.seen)) : nlohmann::json(nullptr)}};
}

std::string format_input_quality(const InputQuality& q) {
  auto pct = [](size_t n, size_t of) { return of ? 100.0 * double(n) / double(of) : 0.0; };
  char b[400];
  std::snprintf(b, sizeof b,
                "input quality: %zu meshes: watertight %.1f%%, outward %.1f%% (of %zu with a closed part), consistently "
                "wound %.1f%%, non-manifold %.1f%%, mostly back-facing from outside %.1f%% (front-facing share %.3f on "
                "average)\n",
                q.meshes, pct(q.watertight, q.meshes), pct(q.outward, q.with_closed), q.with_closed,
                pct(q.consistent, q.meshes), pct(q.non_manifold, q.meshes), pct(q.mostly_back_facing, q.seen),
                q.seen ? q.front_share_sum / double(q.seen) : 0.0);
  return b;
}

}  // namespace edgebench
