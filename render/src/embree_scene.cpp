#include "embree_scene.h"

#include <cstring>
#include <limits>
#include <string>

namespace edgebench::render {
namespace {

RTCDevice shared_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw MeshError("cannot create an Embree device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    return d;
  }();
  return device;
}

}  // namespace

EmbreeScene::EmbreeScene(const Mesh& mesh) {
  RTCDevice device = shared_device();
  scene_ = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  // Watertight hits: a pixel-centre ray exactly on an edge two triangles share hits one of
  // them (without the flag it could miss both: covered pixels with depth 0 on image diagonals).
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertex_count()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.face_count()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    rtcReleaseScene(scene_);
    throw MeshError("Embree cannot allocate buffers for " + std::to_string(mesh.face_count()) + " faces");
  }
  std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(float));
  std::memcpy(indices, mesh.faces.data(), mesh.faces.size() * sizeof(uint32_t));
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  if (RTCError e = rtcGetDeviceError(device); e != RTC_ERROR_NONE) {
    rtcReleaseScene(scene_);
    throw MeshError("Embree cannot build the scene (error " + std::to_string(int(e)) + ")");
  }
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

// The fields Embree reads but never writes are set once per thread.
void EmbreeScene::intersect16(const float org[3], Packet& p, int count) const {
  thread_local struct Rays {
    alignas(64) RTCRayHit16 rh;
    Rays() {
      for (int i = 0; i < 16; ++i) {
        rh.ray.tnear[i] = 0.0f, rh.ray.time[i] = 0.0f;
        rh.ray.mask[i] = ~0u, rh.ray.id[i] = unsigned(i), rh.ray.flags[i] = 0;
      }
    }
  } rays;
  RTCRayHit16& rh = rays.rh;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) {
    const int lane = i < count ? i : 0;
    valid[i] = i < count ? -1 : 0;
    rh.ray.org_x[i] = org[0], rh.ray.org_y[i] = org[1], rh.ray.org_z[i] = org[2];
    rh.ray.dir_x[i] = p.dir_x[lane], rh.ray.dir_y[i] = p.dir_y[lane], rh.ray.dir_z[i] = p.dir_z[lane];
    rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, scene_, &context, &rh);
  for (int i = 0; i < count; ++i) {
    const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    p.face[i] = rh.hit.primID[i], p.u[i] = rh.hit.u[i], p.v[i] = rh.hit.v[i], p.t[i] = hit ? rh.ray.tfar[i] : -1.0f;
    // Embree 3 reports some rays through an edge or vertex exactly (pixel centres on the image
    // diagonals of the top and bottom views) as hits at t = 0, also in robust mode, single or
    // packet: no surface in front of the camera lies there, so it is a miss (the pixel then
    // takes its depth from a covered sample, render_view.cpp).
    if (!(p.t[i] > 0)) p.t[i] = -1.0f;
  }
}

}  // namespace edgebench::render
