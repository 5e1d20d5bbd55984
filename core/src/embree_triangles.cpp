#include "edgebench/core/embree_triangles.h"

#include <cstring>
#include <string>

namespace edgebench {

RTCDevice embree_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw MeshError("cannot create an Embree device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    return d;
  }();
  return device;
}

EmbreeTriangles::EmbreeTriangles(const std::vector<float>& positions, const std::vector<uint32_t>& faces,
                                 RTCBuildQuality quality) {
  RTCDevice device = embree_device();
  scene_ = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene_, quality);
  // Robust: a ray through an edge two faces share hits one of them, never neither.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const size_t vertices = positions.size() / 3, triangles = faces.size() / 3;
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), vertices));
  auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), triangles));
  if (!v || !f) {
    rtcReleaseGeometry(geometry);
    rtcReleaseScene(scene_);
    throw MeshError("Embree cannot allocate buffers for " + std::to_string(triangles) + " faces");
  }
  std::memcpy(v, positions.data(), positions.size() * sizeof(float));
  std::memcpy(f, faces.data(), faces.size() * sizeof(uint32_t));
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  if (RTCError e = rtcGetDeviceError(device); e != RTC_ERROR_NONE) {
    rtcReleaseScene(scene_);
    throw MeshError("Embree cannot build the scene (error " + std::to_string(int(e)) + ")");
  }
}

EmbreeTriangles::~EmbreeTriangles() { rtcReleaseScene(scene_); }

}  // namespace edgebench
