// Visibility of one view (sample_visibility.h).
//
// A pixel no triangle can reach (`coverage`) has no samples resolved: its rays would all miss.
// Rays are traced in fixed packets, so that a hit never depends on which other rays are traced
// (Embree breaks ties between triangles sharing an edge by the packet's traversal order): the
// jittered samples of `group` consecutive pixels of a tile row (16 rays where spp divides 16),
// and the centre rays of a tile row. The rasterizer resolves the same samples.
#include "sample_visibility.h"

#include <algorithm>
#include <cmath>

#include "edgebench/core/random.h"

namespace edgebench::render {
namespace {

// Image position (u, v) of world point p (pixels, u right, v down); false when p is not in
// front of the camera (its projection is unbounded).
bool project(const Camera& c, const double p[3], double& u, double& v) {
  const double d[3] = {p[0] - c.origin[0], p[1] - c.origin[1], p[2] - c.origin[2]};
  const double z = d[0] * c.z[0] + d[1] * c.z[1] + d[2] * c.z[2];
  if (!(z > 1e-9)) return false;
  u = c.fx * (d[0] * c.x[0] + d[1] * c.x[1] + d[2] * c.x[2]) / z + c.cx;
  v = c.fy * (d[0] * c.y[0] + d[1] * c.y[1] + d[2] * c.y[2]) / z + c.cy;
  return true;
}

// Pixels the object's bounding box can cover; the whole image when a corner is not in front
// of the camera.
PixelRect projected_bbox(const Camera& c, const double* bmin, const double* bmax) {
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    double p[3], u, v;
    for (int i = 0; i < 3; ++i) p[i] = (corner >> i) & 1 ? bmax[i] : bmin[i];
    if (!project(c, p, u, v)) return {0, 0, c.width, c.height};
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  auto clampi = [](double x, int hi) { return int(std::clamp(x, 0.0, double(hi))); };
  return {clampi(std::floor(u0) - 1, c.width), clampi(std::floor(v0) - 1, c.height), clampi(std::ceil(u1) + 1, c.width),
          clampi(std::ceil(v1) + 1, c.height)};
}

// Which pixels of `rect` a triangle may reach: those within 1.5 pixels (in x and y) of a
// face's projection, half a pixel for the samples' spread and one of slack for rounding
// (Embree intersects in float). A ray through any other pixel misses every triangle, so its
// packet need not be traced and the images are the same bytes. All pixels when a vertex is not
// in front of the camera (its projection is unbounded). Cost: one projection per vertex and
// three edge tests per pixel of each face's grown bounding box, per view.
std::vector<uint8_t> coverage(const Mesh& mesh, const Camera& c, const PixelRect& rect) {
  constexpr double kReach = 1.5;
  const int width = rect.x1 - rect.x0, height = rect.y1 - rect.y0;
  std::vector<uint8_t> mask(size_t(width) * size_t(height), 0);
  std::vector<double> uv(2 * mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const double p[3] = {mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]};
    if (!project(c, p, uv[2 * i], uv[2 * i + 1])) return std::vector<uint8_t>(mask.size(), 1);
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const double* q[3];
    for (int k = 0; k < 3; ++k) q[k] = &uv[2 * size_t(mesh.faces[3 * f + k])];
    const double u0 = std::min({q[0][0], q[1][0], q[2][0]}), u1 = std::max({q[0][0], q[1][0], q[2][0]});
    const double v0 = std::min({q[0][1], q[1][1], q[2][1]}), v1 = std::max({q[0][1], q[1][1], q[2][1]});
    const int x0 = int(std::clamp(std::floor(u0 - kReach), double(rect.x0), double(rect.x1)));
    const int x1 = int(std::clamp(std::ceil(u1 + kReach), double(rect.x0), double(rect.x1)));
    const int y0 = int(std::clamp(std::floor(v0 - kReach), double(rect.y0), double(rect.y1)));
    const int y1 = int(std::clamp(std::ceil(v1 + kReach), double(rect.y0), double(rect.y1)));
    // Edge k: e(x, y) = a x + b y + c, >= 0 inside; a point within kReach of the pixel centre
    // in x and y moves e by at most kReach (|a| + |b|).
    const double area = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
    const double side = area > 0 ? 1 : area < 0 ? -1 : 0;  // 0: edge-on, the whole box is kept
    double a[3], b[3], e0[3], slack[3];
    for (int k = 0; k < 3; ++k) {
      const double* p = q[k];
      const double* n = q[(k + 1) % 3];
      a[k] = side * (p[1] - n[1]), b[k] = side * (n[0] - p[0]);
      e0[k] = side * (p[0] * n[1] - p[1] * n[0]);
      slack[k] = kReach * (std::abs(a[k]) + std::abs(b[k]));
    }
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = &mask[size_t(y - rect.y0) * width - rect.x0];
      for (int x = x0; x < x1; ++x) {
        bool reached = true;
        for (int k = 0; k < 3; ++k) reached &= a[k] * (x + 0.5) + b[k] * (y + 0.5) + e0[k] >= -slack[k];
        row[x] |= uint8_t(reached);
      }
    }
  }
  return mask;
}

}  // namespace

void camera_to_world(const Camera& c, double a, double b, double d, float out[3]) {
  for (int k = 0; k < 3; ++k) out[k] = float(c.x[k] * a + c.y[k] * b + c.z[k] * d);
}

ViewVisibility::ViewVisibility(const Mesh& mesh, const EmbreeScene& scene, const double* bbox_min, const double* bbox_max,
                               const Camera& camera, const RenderOptions& options, const uint8_t* needs_barycentrics)
    : mesh_(mesh), scene_(scene), cam_(camera), options_(options), needs_barycentrics_(needs_barycentrics) {
  rect_ = projected_bbox(cam_, bbox_min, bbox_max);
  samples_per_pixel_ = options.spp + 1;
  const int grid = int(std::lround(std::sqrt(double(options.spp))));
  stratified_ = grid * grid == options.spp ? grid : 0;
  group_ = std::max(1, 16 / options.spp);
  for (int k = 0; k < 3; ++k) origin_[k] = float(cam_.origin[k]);
  if (rect_.x1 <= rect_.x0 || rect_.y1 <= rect_.y0) return;  // no tiles
  tiles_x_ = (rect_.x1 - rect_.x0 + kTile - 1) / kTile;
  tiles_y_ = (rect_.y1 - rect_.y0 + kTile - 1) / kTile;
  coverage_ = coverage(mesh_, cam_, rect_);
  rasterized_ = !options.trace_only && screen_.build(mesh_, cam_, rect_.x0, rect_.y0, rect_.x1, rect_.y1, kTile);
}

size_t ViewVisibility::resolve_tile(int index, TileSamples& t) const {
  t.x0 = rect_.x0 + (index % tiles_x_) * kTile, t.y0 = rect_.y0 + (index / tiles_x_) * kTile;
  t.x1 = std::min(t.x0 + kTile, rect_.x1), t.y1 = std::min(t.y0 + kTile, rect_.y1);
  if (!choose_pixels(t)) return 0;  // every ray would miss: the tile stays background
  t.ox.resize(size_t(kTile) * kTile * samples_per_pixel_);  // every entry a tile uses is written below
  t.oy.resize(t.ox.size());
  t.hits.resize(t.ox.size());
  place_samples(t);
  return rasterized_ ? rasterize(index, t) : trace(t);
}

// Which pixels of the tile have their samples resolved: those of a packet group a triangle may
// reach, and every centre of a row with one. Returns whether any pixel is.
bool ViewVisibility::choose_pixels(TileSamples& t) const {
  const int width = rect_.x1 - rect_.x0;
  bool any = false;
  for (int y = t.y0; y < t.y1; ++y) {
    const uint8_t* row = coverage_.data() + size_t(y - rect_.y0) * width - rect_.x0;
    bool row_resolved = false;
    for (int x = t.x0; x < t.x1; x += group_) {
      const int end = std::min(x + group_, t.x1);
      const bool reached = std::find(row + x, row + end, uint8_t(1)) != row + end;
      for (int i = x; i < end; ++i) t.pixel_resolved[t.pixel(i, y)] = reached;
      row_resolved |= reached;
    }
    t.row_resolved[y - t.y0] = row_resolved;
    any |= row_resolved;
  }
  return any;
}

// Sample positions of the resolved pixels: spp jittered samples (stratified on a k x k grid
// when spp = k^2, else uniform in the pixel), then the pixel centre. The jitter of a pixel is
// seeded by (seed, pixel), so images do not depend on how pixels are split among threads. The
// grid cell is counted, not divided out: an integer division per sample was a fifth of this
// loop.
void ViewVisibility::place_samples(TileSamples& t) const {
  const int spp = options_.spp, grid = stratified_;
  const double cell = grid > 0 ? 1.0 / grid : 1.0;
  for (int y = t.y0; y < t.y1; ++y) {
    if (!t.row_resolved[y - t.y0]) continue;
    for (int x = t.x0; x < t.x1; ++x) {
      const size_t base = t.at(x, y, 0, samples_per_pixel_);
      double* ox = &t.ox[base];
      double* oy = &t.oy[base];
      ox[spp] = oy[spp] = 0.5;
      if (!t.pixel_resolved[t.pixel(x, y)]) continue;
      Random r(options_.seed ^ (uint64_t(y) * uint64_t(cam_.width) + uint64_t(x)) * 0x9E3779B97F4A7C15ull);
      for (int s = 0, cx = 0, cy = 0; s < spp; ++s) {
        const double dx = r.uniform(), dy = r.uniform();
        ox[s] = grid > 0 ? (cx + dx) * cell : dx, oy[s] = grid > 0 ? (cy + dy) * cell : dy;
        if (grid > 0 && ++cx == grid) cx = 0, ++cy;
      }
    }
  }
}

// Sample packets, then the row's centre packet: 16 rays each where the group fills them. At 16
// spp a sample packet is one pixel's samples, the most coherent rays there are (16 lanes,
// AVX-512 wide). A camera ray through image point (u, v) has the camera-frame direction
// ((u - cx) / fx, (v - cy) / fy, 1), so its hit distance t is the planar depth. Returns the
// number of rays traced.
size_t ViewVisibility::trace(TileSamples& t) const {
  EmbreeScene::Packet p;
  size_t ray[16];
  int count = 0;
  size_t traced = 0;
  auto flush = [&] {
    traced += size_t(count);
    scene_.intersect16(origin_, p, count);
    for (int i = 0; i < count; ++i) t.hits[ray[i]] = {p.face[i], p.u[i], p.v[i], p.t[i]};
    count = 0;
  };
  auto add = [&](int x, int y, size_t r) {
    float d[3];
    camera_to_world(cam_, (x + t.ox[r] - cam_.cx) / cam_.fx, (y + t.oy[r] - cam_.cy) / cam_.fy, 1, d);
    p.dir_x[count] = d[0], p.dir_y[count] = d[1], p.dir_z[count] = d[2];
    ray[count++] = r;
    if (count == 16) flush();
  };
  const int spp = options_.spp;
  for (int y = t.y0; y < t.y1; ++y) {
    if (!t.row_resolved[y - t.y0]) continue;
    for (int x = t.x0; x < t.x1; x += group_) {
      if (!t.pixel_resolved[t.pixel(x, y)]) continue;
      for (int i = x; i < std::min(x + group_, t.x1); ++i)
        for (int s = 0; s < spp; ++s) add(i, y, t.at(i, y, s, samples_per_pixel_));
      if (count > 0) flush();
    }
    for (int x = t.x0; x < t.x1; ++x) add(x, y, t.at(x, y, spp, samples_per_pixel_));
    if (count > 0) flush();
  }
  return traced;
}

// The same hits as trace's (up to rounding and the face a sample exactly on a shared edge
// goes to) from the rasterized projection: the nearest face per sample; the barycentrics where
// shading reads them; the rasterizer's single-precision depth (depth_at gives the plane's, in
// double precision, for the sample that gives the pixel its depth). Only the resolved pixels
// are rasterized. Returns the samples resolved.
size_t ViewVisibility::rasterize(int index, TileSamples& t) const {
  thread_local std::vector<uint32_t> faces;
  thread_local std::vector<float> inv_depth;
  faces.resize(t.hits.size()), inv_depth.resize(t.hits.size());
  const int n = samples_per_pixel_;
  screen_.nearest_faces(index, t.x0, t.y0, t.x1, t.y1, t.pixel_resolved, t.ox.data(), t.oy.data(), n, faces.data(), inv_depth.data());
  size_t resolved = 0;
  for (int y = t.y0; y < t.y1; ++y)
    for (int x = t.x0; x < t.x1; ++x) {
      if (!t.pixel_resolved[t.pixel(x, y)]) continue;
      resolved += size_t(n);
      const size_t base = t.at(x, y, 0, n);
      for (size_t r = base; r < base + size_t(n); ++r) {
        Hit& h = t.hits[r];
        h = {faces[r], 0, 0, faces[r] == kNoFace ? -1.0f : 1.0f / inv_depth[r]};
        if (h.face != kNoFace && (!needs_barycentrics_ || needs_barycentrics_[h.face]))
          screen_.barycentrics_at(h.face, x + t.ox[r], y + t.oy[r], h.u, h.v);
      }
    }
  return resolved;
}

}  // namespace edgebench::render
