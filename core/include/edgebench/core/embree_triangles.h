// Embree for the libraries that cast rays or query points (core's outside visibility and surface
// distance, render's views): one device per process (created on first use, thread-safe; Embree
// objects of one device may be used from any thread) and a scene of one triangle mesh.
#pragma once
#include <embree3/rtcore.h>

#include <vector>

#include "edgebench/core/mesh.h"

namespace edgebench {

RTCDevice embree_device();

// A scene of one triangle geometry over `positions` (3 floats per vertex) and `faces`, robust
// (a ray through an edge two faces share hits one of them, never neither), built at `quality`
// and committed; released on destruction. Throws MeshError when Embree cannot build it.
// Cost: the BVH build, O(F log F).
class EmbreeTriangles {
 public:
  EmbreeTriangles(const std::vector<float>& positions, const std::vector<uint32_t>& faces,
                  RTCBuildQuality quality = RTC_BUILD_QUALITY_MEDIUM);
  ~EmbreeTriangles();
  EmbreeTriangles(const EmbreeTriangles&) = delete;
  EmbreeTriangles& operator=(const EmbreeTriangles&) = delete;
  RTCScene scene() const { return scene_; }

 private:
  RTCScene scene_ = nullptr;
};

}  // namespace edgebench
