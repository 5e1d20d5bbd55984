// One Embree device per process for core's ray casts and point queries (created on first use,
// thread-safe; Embree objects of one device may be used from any thread).
#pragma once
#include <embree3/rtcore.h>

#include "edgebench/core/mesh.h"

namespace edgebench {

RTCDevice embree_device();

// A scene of one triangle geometry over `positions` (3 floats per vertex) and `faces`, committed;
// released on destruction. Throws MeshError when Embree cannot build it.
class EmbreeTriangles {
 public:
  EmbreeTriangles(const std::vector<float>& positions, const std::vector<uint32_t>& faces);
  ~EmbreeTriangles();
  EmbreeTriangles(const EmbreeTriangles&) = delete;
  EmbreeTriangles& operator=(const EmbreeTriangles&) = delete;
  RTCScene scene() const { return scene_; }

 private:
  RTCScene scene_ = nullptr;
};

}  // namespace edgebench
