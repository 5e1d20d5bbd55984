// What a corpus looks like before training: how many meshes are closed, outward, consistently
// wound, non-manifold (`stats`, `report table1`).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "edgebench/metrics/corpus.h"

namespace edgebench {

struct InputQuality {
  size_t meshes = 0;
  size_t watertight = 0;       // no boundary and no non-manifold edge
  size_t with_closed = 0;      // at least one closed component
  size_t outward = 0;          // with_closed, and every closed component of positive volume
  size_t consistent = 0;       // no interior edge whose two faces run the same way
  size_t non_manifold = 0;     // a non-manifold edge or vertex
  size_t seen = 0;             // meshes some outside ray hits (outside_visibility)
  size_t mostly_back_facing = 0;  // seen, and front-facing share of the outside-visible area < kMostlyBackFacingBelow (0.49)
  double front_share_sum = 0;  // over the seen meshes (their mean: front_share_sum / seen)
};

// Over each mesh's cleaned float mesh (PreparedMesh::welded, as loaded and oriented by the
// corpus options). Cost: one mesh_quality and one outside_visibility per mesh (O(V + F log F)
// and about 2 ms each), meshes in parallel.
InputQuality input_quality(const Corpus& corpus);
nlohmann::json input_quality_json(const InputQuality& q);
// One line: "input quality: N meshes: watertight a%, outward b% (of c with a closed part), ...,
// mostly back-facing from outside d% (front-facing share e on average)"
std::string format_input_quality(const InputQuality& q);

}  // namespace edgebench
