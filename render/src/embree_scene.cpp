#include "embree_scene.h"

#include <cstring>
#include <limits>
#include <string>

namespace edgebench::render {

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
  rtcIntersect16(valid, triangles_.scene(), &context, &rh);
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

bool EmbreeScene::occluded1(const float org[3], const float dir[3]) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = org[0], ray.org_y = org[1], ray.org_z = org[2];
  ray.dir_x = dir[0], ray.dir_y = dir[1], ray.dir_z = dir[2];
  ray.tnear = 0.0f, ray.time = 0.0f, ray.tfar = std::numeric_limits<float>::infinity();
  ray.mask = ~0u, ray.id = 0, ray.flags = 0;
  rtcOccluded1(triangles_.scene(), &context, &ray);
  return ray.tfar < 0;  // Embree marks an occluded ray by setting its tfar to -inf
}

void EmbreeScene::occluded16(ShadowPacket& p, int count) const {
  alignas(64) RTCRay16 ray;
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) {
    const int lane = i < count ? i : 0;
    valid[i] = i < count ? -1 : 0;
    ray.org_x[i] = p.org_x[lane], ray.org_y[i] = p.org_y[lane], ray.org_z[i] = p.org_z[lane];
    ray.dir_x[i] = p.dir_x[lane], ray.dir_y[i] = p.dir_y[lane], ray.dir_z[i] = p.dir_z[lane];
    ray.tnear[i] = 0.0f, ray.time[i] = 0.0f, ray.tfar[i] = std::numeric_limits<float>::infinity();
    ray.mask[i] = ~0u, ray.id[i] = unsigned(i), ray.flags[i] = 0;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded16(valid, triangles_.scene(), &context, &ray);
  // Embree marks an occluded lane by setting its tfar to -inf.
  for (int i = 0; i < count; ++i) p.blocked[i] = ray.tfar[i] < 0;
}

}  // namespace edgebench::render
