// One Embree 3 triangle scene for a view's rays (core's EmbreeTriangles, built at high quality).
#pragma once
#include "edgebench/core/embree_triangles.h"
#include "edgebench/core/mesh.h"

namespace edgebench::render {

class EmbreeScene {
 public:
  // Copies positions and faces into Embree's buffers and builds the BVH (high quality:
  // every object is traced by (spp + 1) x 40 x 512^2 rays, so build time is paid back).
  explicit EmbreeScene(const Mesh& mesh) : triangles_(mesh.positions, mesh.faces, RTC_BUILD_QUALITY_HIGH) {}

  // Sixteen rays from one origin, lanes 0..count-1 (coherent camera rays: packets of 8 trace
  // about twice as fast as single rays, 16 another ~10% on AVX-512). The caller fills the
  // directions; intersect16 the nearest hits along org + t dir, t in (0, inf): t[i] < 0 marks a
  // miss, else the face, the barycentrics (u, v) of its 2nd and 3rd corners and t.
  struct Packet {
    alignas(64) float dir_x[16], dir_y[16], dir_z[16];
    unsigned face[16];
    float u[16], v[16], t[16];
  };
  void intersect16(const float org[3], Packet& p, int count) const;

  // Sixteen occlusion rays, lanes 0..count-1, each from its own origin along its direction,
  // t in (0, inf) (incoherent: shadow and sky rays). Sets blocked[i] when lane i hits a face.
  struct ShadowPacket {
    alignas(64) float org_x[16], org_y[16], org_z[16], dir_x[16], dir_y[16], dir_z[16];
    uint8_t blocked[16];
  };
  void occluded16(ShadowPacket& p, int count) const;
  // One occlusion ray (a packet with one lane costs about as much as a full one).
  bool occluded1(const float org[3], const float dir[3]) const;

 private:
  EmbreeTriangles triangles_;
};

}  // namespace edgebench::render
