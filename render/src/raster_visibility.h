// The nearest face under each sample of a view, found by rasterizing the faces' projections
// instead of tracing one ray per sample. It applies where every vertex lies in front of the
// camera (so each face projects to a triangle over which 1 / planar depth is linear): the
// default cameras always, a `--distance` inside the object's sphere not (sample_visibility.cpp then
// traces rays with Embree).
//
// Watertight: a sample exactly on an edge two faces share is inside exactly one of them (the
// edge's value is computed the same way for both faces, so one sees exactly the negation of
// the other, and a tie rule gives the zero to one side). Exact: the depth is that of the face's
// plane at the sample (double precision), the barycentrics are perspective-correct.
//
// Cost: build O(V + F + binned (face, tile) pairs) per view; nearest_faces O(pairs of a face
// and a pixel its box reaches in the tile) with three edge tests per pair and, where no edge
// excludes the pixel, per sample three more and a depth test. A tile's faces come side by side
// (the side a closed mesh shows from outside first): one of the second side that lies behind
// every sample's nearest face so far is skipped whole, which halves the work on closed meshes.
#pragma once
#include <cstdint>
#include <vector>

#include "edgebench/core/mesh.h"
#include "edgebench/render/camera.h"

namespace edgebench::render {

constexpr uint32_t kNoFace = 0xffffffffu;

class ScreenMesh {
 public:
  // Projects `mesh` for `cam` and bins its faces into tiles of `tile` x `tile` pixels covering
  // [x0, x1) x [y0, y1), row by row. Returns false, building nothing, when a vertex is not in
  // front of the camera or projects more than 1e5 pixels from the image.
  bool build(const Mesh& mesh, const Camera& cam, int x0, int y0, int x1, int y1, int tile);

  // One tile's samples: pixel p (row-major in the tile, `tile` wide, origin (px0, py0) in the
  // image) has `rays` samples at (px + ox[p * rays + s], py + oy[...]), offsets in [0, 1),
  // looked at only where active[p]. Writes the nearest face of each such sample to
  // face[p * rays + s] (kNoFace when none contains it) and 1 / its planar depth there, in
  // single precision, to inv_depth[p * rays + s] (0 when none).
  void nearest_faces(int tile_index, int px0, int py0, int px1, int py1, const uint8_t* active, const double* ox,
                     const double* oy, int rays, uint32_t* face, float* inv_depth) const;

  // Planar depth of face f's plane at image point (sx, sy), in double precision, rounded once.
  float depth_at(uint32_t f, double sx, double sy) const;
  // The weights (u, v) of face f's 2nd and 3rd corners at the point under (sx, sy), as Embree
  // reports them (perspective-correct).
  void barycentrics_at(uint32_t f, double sx, double sy, float& u, float& v) const;

 private:
  struct Face {
    double ea[3], eb[3], ex[3], ey[3];  // edge k (corner k to k + 1): e = ea (x - ex) + eb (y - ey), > 0 inside
    double radius[3];                   // |ea| / 2 + |eb| / 2: how far e moves within a pixel of its centre
    bool owns_zero[3];                  // a sample with e = 0 is inside
    double wa, wb, wc;                  // 1 / planar depth = wa x + wb y + wc
    double inv_z[3], nearest_w;         // per corner 1 / depth; their largest (the nearest point's)
    int x0, y0, x1, y1;                 // pixels its projection can reach, [x0, x1) x [y0, y1)
  };
  int tile_ = 16;
  std::vector<Face> faces_;
  std::vector<uint32_t> bin_start_, bin_faces_;  // faces of tile i: bin_faces_[bin_start_[i] .. bin_start_[i + 1])
  std::vector<uint32_t> bin_split_;              // where tile i's faces of the side seen second begin
};

}  // namespace edgebench::render
