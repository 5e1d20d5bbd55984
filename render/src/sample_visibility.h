// Visibility of one view: the face under each sample of a tile, behind one call. Where every
// vertex is in front of the camera the faces' projections are rasterized (ScreenMesh,
// raster_visibility.h), else Embree rays find them in fixed packets of 16. Shading (which reads
// the hits) lives in render_view.cpp.
#pragma once
#include <cstdint>
#include <vector>

#include "edgebench/core/mesh.h"
#include "edgebench/render/camera.h"
#include "edgebench/render/render.h"
#include "embree_scene.h"
#include "raster_visibility.h"

namespace edgebench::render {

constexpr int kTile = 16;  // tiles of kTile x kTile pixels are resolved and shaded in parallel

struct Hit {
  unsigned face = 0;
  float u = 0, v = 0, t = -1;  // barycentrics of the 2nd and 3rd corners; t: planar depth, < 0: miss
};

struct PixelRect {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};

// One tile's samples: per pixel (row-major within kTile x kTile) `samples_per_pixel` of them,
// spp jittered ones (colour, alpha) then the pixel centre (normal, depth).
struct TileSamples {
  int x0, y0, x1, y1;
  std::vector<double> ox, oy;  // per sample: its offset from the pixel's corner
  std::vector<Hit> hits;       // per sample: the nearest face, or a miss
  uint8_t pixel_resolved[kTile * kTile];  // per pixel: its samples are resolved (a triangle may reach it)
  uint8_t row_resolved[kTile];            // per row: some pixel of it is
  size_t pixel(int x, int y) const { return size_t((y - y0) * kTile + (x - x0)); }
  size_t at(int x, int y, int sample, int samples_per_pixel) const { return pixel(x, y) * samples_per_pixel + sample; }
};

// World direction of camera-frame vector (a, b, d) (x right, y down, z forward).
void camera_to_world(const Camera& c, double a, double b, double d, float out[3]);

class ViewVisibility {
 public:
  // Projects the object's bounding box (bbox_min/max) and faces once for the view. `mesh` and
  // `scene` (the same triangles) outlive this object. needs_barycentrics[f]: shading reads the
  // barycentrics of f's hits (textures, vertex colours); null: every face's (a preview draws
  // edges). Cost: one
  // projection per vertex, the rasterizer's setup (raster_visibility.h) and a coverage test per
  // pixel of each face's grown box.
  ViewVisibility(const Mesh& mesh, const EmbreeScene& scene, const double* bbox_min, const double* bbox_max, const Camera& camera,
                 const RenderOptions& options, const uint8_t* needs_barycentrics);

  const PixelRect& rect() const { return rect_; }  // pixels the object may cover (empty: nothing to draw)
  int tiles() const { return tiles_x_ * tiles_y_; }
  int samples_per_pixel() const { return samples_per_pixel_; }

  // Tile `index` (row-major over rect in kTile steps): which pixels are resolved, their sample
  // positions (jitter seeded by (seed, pixel): images do not depend on threads) and the face
  // each sample sees. Returns the samples resolved; 0 when no triangle can reach the tile (it
  // stays background). Thread-safe: tiles in parallel, each with its own TileSamples.
  size_t resolve_tile(int index, TileSamples& t) const;

  // Planar depth at sample position (x, y) of a hit on `face` with the hit's own t: the face's
  // plane in double precision when rasterized, else Embree's t.
  float depth_at(const Hit& h, double x, double y) const { return rasterized_ ? screen_.depth_at(h.face, x, y) : h.t; }

 private:
  bool choose_pixels(TileSamples& t) const;
  void place_samples(TileSamples& t) const;
  size_t trace(TileSamples& t) const;
  size_t rasterize(int index, TileSamples& t) const;

  const Mesh& mesh_;
  const EmbreeScene& scene_;
  const Camera& cam_;
  const RenderOptions& options_;
  const uint8_t* needs_barycentrics_;
  PixelRect rect_;
  int tiles_x_ = 0, tiles_y_ = 0;
  int samples_per_pixel_;  // spp jittered + 1 through the centre
  int stratified_;         // k when spp = k^2 (jitter on a k x k grid), else 0
  int group_;              // pixels whose samples share Embree packets
  float origin_[3];
  std::vector<uint8_t> coverage_;  // per pixel of rect, row-major: a triangle may reach it
  ScreenMesh screen_;
  bool rasterized_ = false;
};

}  // namespace edgebench::render
