// The studio shading model's light that does not depend on the camera: for each point of a
// face's side, whether the key light reaches it (a hard shadow) and how much of the uniform
// environment it sees (ambient occlusion, cosine-weighted), both with Embree occlusion rays.
//
// The lights are fixed to the world, so these values are the same in every view: they are
// kept on a lattice over each face (spacing about `cell` in the render frame, where the object
// is 1 across) and computed on first need, once per object, then interpolated in every view.
// A lattice point is computed by whichever thread first needs it; its value depends only on
// the point (deterministic ray directions), so images do not depend on the thread count.
//
// Cost: O(F) memory for the lattice offsets, 5 bytes per lattice point and side; a point costs
// one packet of 16 rays for the environment and one ray for the key light, and only points
// near a sample some view shades are computed (hidden and back sides cost nothing).
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "edgebench/core/mesh.h"
#include "edgebench/render/render.h"
#include "embree_scene.h"
#include "vec3f.h"

namespace edgebench::render {

class SurfaceLighting {
 public:
  // `unit_normals`: per face by its winding (zero for a face of zero area); `shading_normals`:
  // per vertex, unit, or empty (then the face's normal). `cell`: lattice spacing; the lattice
  // grows coarser where it would exceed kMaxLatticePoints.
  SurfaceLighting(const Mesh& mesh, const EmbreeScene& bvh, const float* unit_normals, const std::vector<float>& shading_normals,
                  const StudioLights& lights, double cell);
  ~SurfaceLighting();
  SurfaceLighting(const SurfaceLighting&) = delete;
  SurfaceLighting& operator=(const SurfaceLighting&) = delete;

  // At barycentrics (u, v) of face f's side `back`: the key light's visibility (0..1, between
  // lattice points interpolated) and the environment's (0..1: 1 where nothing occludes).
  void at(unsigned face, bool back, float u, float v, float& key_visible, float& environment_visible) const;

  static constexpr size_t kMaxLatticePoints = size_t(1) << 24;

 private:
  struct Point {
    uint16_t environment;  // share of the sky seen, x 65535
    uint8_t key;           // 1: the key sun reaches it
  };
  Point point(unsigned face, bool back, uint32_t i, uint32_t j) const;
  Point compute(unsigned face, bool back, uint32_t i, uint32_t j) const;

  const Mesh& mesh_;
  const EmbreeScene& bvh_;
  const float* unit_normals_;
  const std::vector<float>& shading_normals_;
  Vec3f key_;  // toward the key sun, unit (the only light the lattice needs)
  std::vector<uint16_t> divisions_;  // per face: lattice intervals along each edge (>= 1)
  std::vector<uint64_t> offset_;     // per face: its first lattice point; points of both sides follow
  mutable std::vector<Point> points_;
  mutable std::unique_ptr<std::atomic<uint8_t>[]> state_;  // per point: 0 empty, 1 being computed, 2 ready
};

}  // namespace edgebench::render
