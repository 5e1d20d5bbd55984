#include "raster_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edgebench/core/face_normals.h"

namespace edgebench::render {
namespace {

struct Projected {
  double x, y;  // image position, pixels
};

// Lexicographic order of image positions: the canonical direction of an edge.
bool before(const Projected& a, const Projected& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// Beyond this many pixels from the image a projection is left to Embree's rays: a vertex almost
// beside the camera, where single-precision edge tests would lose their sub-pixel accuracy.
constexpr double kFarthestPixel = 1e5;

}  // namespace

bool ScreenMesh::build(const Mesh& mesh, const Camera& c, int x0, int y0, int x1, int y1, int tile) {
  const size_t n = mesh.vertex_count();
  std::vector<Projected> image(n);
  std::vector<double> camera_xyz(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const double d[3] = {mesh.positions[3 * i] - c.origin[0], mesh.positions[3 * i + 1] - c.origin[1], mesh.positions[3 * i + 2] - c.origin[2]};
    double* q = &camera_xyz[3 * i];
    q[0] = d[0] * c.x[0] + d[1] * c.x[1] + d[2] * c.x[2];
    q[1] = d[0] * c.y[0] + d[1] * c.y[1] + d[2] * c.y[2];
    q[2] = d[0] * c.z[0] + d[1] * c.z[1] + d[2] * c.z[2];
    if (!(q[2] > 1e-9)) return false;
    image[i] = {c.fx * q[0] / q[2] + c.cx, c.fy * q[1] / q[2] + c.cy};
    if (!(std::abs(image[i].x) < kFarthestPixel && std::abs(image[i].y) < kFarthestPixel)) return false;
  }
  tile_ = tile;
  const int tiles_x = (x1 - x0 + tile - 1) / tile, tiles_y = (y1 - y0 + tile - 1) / tile;
  faces_.assign(mesh.face_count(), Face{});
  bin_start_.assign(size_t(tiles_x) * tiles_y + 1, 0);
  std::vector<int> tile_box(4 * mesh.face_count(), 0);  // tx0, ty0, tx1, ty1 (empty: tx0 = tx1)
  std::vector<uint8_t> back(mesh.face_count());          // the camera sees the face's back
  double volume = 0;                                     // 6 x the signed volume: > 0 when the faces point outward
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* tri = &mesh.faces[3 * f];
    const Projected p[3] = {image[tri[0]], image[tri[1]], image[tri[2]]};
    const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    Face& face = faces_[f];
    const double* q[3] = {&camera_xyz[3 * tri[0]], &camera_xyz[3 * tri[1]], &camera_xyz[3 * tri[2]]};
    double nrm[3];
    face_cross(camera_xyz.data(), tri, nrm);
    const double h = nrm[0] * q[0][0] + nrm[1] * q[0][1] + nrm[2] * q[0][2];
    if (!(area != 0) || !(h != 0) || !std::isfinite(area)) continue;  // edge-on: no sample lies inside
    back[f] = h > 0, volume += h;
    const double side = area > 0 ? 1 : -1;
    for (int k = 0; k < 3; ++k) {
      const Projected& from = p[k];
      const Projected& to = p[(k + 1) % 3];
      const bool forward = before(from, to);
      const Projected& r = forward ? from : to;
      const Projected& o = forward ? to : from;
      const double m = forward ? side : -side;  // orient(from, to, s) = m' canon(s); inside has the sign of area
      face.ea[k] = -(o.y - r.y) * m, face.eb[k] = (o.x - r.x) * m;
      face.ex[k] = r.x, face.ey[k] = r.y;
      face.radius[k] = 0.5 * (std::abs(face.ea[k]) + std::abs(face.eb[k]));
      const double dx = side * (to.x - from.x), dy = side * (to.y - from.y);
      face.owns_zero[k] = dy > 0 || (dy == 0 && dx < 0);  // exactly one of two opposite directions
    }
    face.wa = nrm[0] / (h * c.fx), face.wb = nrm[1] / (h * c.fy);
    face.wc = (nrm[2] - nrm[0] * c.cx / c.fx - nrm[1] * c.cy / c.fy) / h;
    for (int k = 0; k < 3; ++k) face.inv_z[k] = 1 / q[k][2];
    face.nearest_w = std::max({face.inv_z[0], face.inv_z[1], face.inv_z[2]});
    auto clampi = [](double v, int lo, int hi) { return int(std::clamp(v, double(lo), double(hi))); };
    face.x0 = clampi(std::floor(std::min({p[0].x, p[1].x, p[2].x})), x0, x1);
    face.x1 = clampi(std::floor(std::max({p[0].x, p[1].x, p[2].x})) + 1, x0, x1);
    face.y0 = clampi(std::floor(std::min({p[0].y, p[1].y, p[2].y})), y0, y1);
    face.y1 = clampi(std::floor(std::max({p[0].y, p[1].y, p[2].y})) + 1, y0, y1);
    if (face.x0 >= face.x1 || face.y0 >= face.y1) continue;
    int* b = &tile_box[4 * f];
    b[0] = (face.x0 - x0) / tile, b[1] = (face.y0 - y0) / tile, b[2] = (face.x1 - 1 - x0) / tile + 1, b[3] = (face.y1 - 1 - y0) / tile + 1;
    for (int ty = b[1]; ty < b[3]; ++ty)
      for (int tx = b[0]; tx < b[2]; ++tx) ++bin_start_[size_t(ty) * tiles_x + tx + 1];
  }
  for (size_t i = 1; i < bin_start_.size(); ++i) bin_start_[i] += bin_start_[i - 1];
  bin_faces_.resize(bin_start_.back());
  std::vector<uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
  // The side a closed mesh shows from outside first (its front when the faces point outward),
  // so that the other side's faces, behind it, are mostly skipped (nearest_faces).
  const uint8_t first = volume > 0 ? 0 : 1;
  for (uint8_t side : {first, uint8_t(1 - first)}) {
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      if (back[f] != side) continue;
      const int* b = &tile_box[4 * f];
      for (int ty = b[1]; ty < b[3]; ++ty)
        for (int tx = b[0]; tx < b[2]; ++tx) bin_faces_[fill[size_t(ty) * tiles_x + tx]++] = uint32_t(f);
    }
    if (side == first) bin_split_.assign(fill.begin(), fill.end());
  }
  return true;
}

namespace {

// One face's edges and depth in single precision, relative to a tile's corner (so the
// coordinates are small and the rounding is that of Embree's float ray test). A face and its
// neighbour across an edge get the same numbers with opposite signs (build's canonical edges),
// so each evaluates exactly the other's negation there.
struct FaceLanes {
  float a[3], b[3], x[3], y[3], radius[3];  // radius: how far e moves within a pixel of its centre
  bool owns_zero[3];
  float wa, wb, wc;
  float nearest_w;  // no sample of the face has a larger 1 / depth
};

// The samples of the face's pixels in one tile: per sample three edge tests and a depth test,
// without branches, so that the compiler runs 8 or 16 samples at once; compiled for AVX-512,
// AVX2 and the baseline (chosen at load time). The build keeps floating-point contraction off,
// so every variant rounds the same way. A pixel is skipped where an edge excludes its square
// whole (beyond a margin for rounding: its samples would all fail that edge's test) and where
// every sample already has a nearer face than any of this one's (`far`, see nearest_faces).
__attribute__((target_clones("avx512f", "avx2", "default"))) void rasterize_face(
    const FaceLanes& lanes, uint32_t id, int xa, int xb, int ya, int yb, int tile, const uint8_t* active, const float* far,
    const float* sx, const float* sy, int rays, float* __restrict__ nearest, uint32_t* __restrict__ face) {
  const FaceLanes f = lanes;  // a copy the stores below cannot alias: its fields stay in registers
  const int own[3] = {int(f.owns_zero[0]), int(f.owns_zero[1]), int(f.owns_zero[2])};
  for (int y = ya; y < yb; ++y) {
    // Edge k at the best point of pixel x's square: a x + reach[k]; the margin bounds rounding.
    float reach[3], margin[3];
    for (int k = 0; k < 3; ++k) {
      const float along_x = f.a[k] * (0.5f - f.x[k]), along_y = f.b[k] * (float(y) + 0.5f - f.y[k]);
      reach[k] = along_x + along_y + f.radius[k];
      margin[k] = -1e-5f * (std::abs(along_x) + std::abs(along_y) + std::abs(f.a[k]) * float(tile) + f.radius[k]);
    }
    for (int x = xa; x < xb; ++x) {
      const size_t p = size_t(y) * size_t(tile) + size_t(x);
      if (!active[p] || far[p] > f.nearest_w) continue;
      const float fx = float(x);
      if (f.a[0] * fx + reach[0] < margin[0] || f.a[1] * fx + reach[1] < margin[1] || f.a[2] * fx + reach[2] < margin[2]) continue;
      const size_t base = p * size_t(rays);
      const float* px = sx + base;
      const float* py = sy + base;
      float* w_near = nearest + base;
      uint32_t* id_near = face + base;
      for (int s = 0; s < rays; ++s) {  // one lane per sample
        const float e0 = f.a[0] * (px[s] - f.x[0]) + f.b[0] * (py[s] - f.y[0]);
        const float e1 = f.a[1] * (px[s] - f.x[1]) + f.b[1] * (py[s] - f.y[1]);
        const float e2 = f.a[2] * (px[s] - f.x[2]) + f.b[2] * (py[s] - f.y[2]);
        const int in = (int(e0 > 0) | (int(e0 == 0) & own[0])) & (int(e1 > 0) | (int(e1 == 0) & own[1])) &
                       (int(e2 > 0) | (int(e2 == 0) & own[2]));
        const float w = f.wa * px[s] + f.wb * py[s] + f.wc, w_old = w_near[s];
        const uint32_t id_old = id_near[s];
        const int take = in & (int(w > w_old) | (int(w == w_old) & int(id < id_old)));  // equal depths: the first face
        w_near[s] = take ? w : w_old;
        id_near[s] = take ? id : id_old;
      }
    }
  }
}

// Per active pixel the least 1 / depth of its samples' nearest faces (0 when one has none
// yet) into `far`; returns the least of those (0 when there is none).
float farthest_nearest(int px0, int py0, int px1, int py1, int tile, const uint8_t* active, int rays, const float* inv_depth,
                       float* far) {
  float least = std::numeric_limits<float>::infinity();
  for (int y = py0; y < py1; ++y)
    for (int x = px0; x < px1; ++x) {
      const size_t p = size_t(y - py0) * size_t(tile) + size_t(x - px0);
      if (!active[p]) continue;
      far[p] = *std::min_element(inv_depth + p * size_t(rays), inv_depth + (p + 1) * size_t(rays));
      least = std::min(least, far[p]);
    }
  return least == std::numeric_limits<float>::infinity() ? 0 : least;
}

}  // namespace

void ScreenMesh::nearest_faces(int tile_index, int px0, int py0, int px1, int py1, const uint8_t* active, const double* ox,
                               const double* oy, int rays, uint32_t* face, float* inv_depth) const {
  thread_local std::vector<float> sx, sy;  // sample positions in the tile
  sx.resize(size_t(tile_) * tile_ * rays), sy.resize(sx.size());
  for (int y = py0; y < py1; ++y)
    for (int x = px0; x < px1; ++x) {
      const size_t p = size_t(y - py0) * tile_ + size_t(x - px0);
      if (!active[p]) continue;
      for (size_t r = p * rays; r < (p + 1) * rays; ++r) {
        sx[r] = float((x - px0) + ox[r]), sy[r] = float((y - py0) + oy[r]);
        face[r] = kNoFace, inv_depth[r] = 0;
      }
    }
  // After the first side: per pixel and for the tile the least 1 / depth of a sample's nearest
  // face. A face nowhere nearer than that (the 1e-5 covers rounding) passes no depth test there.
  thread_local std::vector<float> pixel_far;
  pixel_far.assign(size_t(tile_) * tile_, 0.0f);
  float farthest = 0;
  for (uint32_t i = bin_start_[tile_index]; i < bin_start_[tile_index + 1]; ++i) {
    if (i == bin_split_[tile_index]) farthest = farthest_nearest(px0, py0, px1, py1, tile_, active, rays, inv_depth, pixel_far.data());
    const Face& t = faces_[bin_faces_[i]];
    const float nearest_w = float(t.nearest_w) * 1.00001f;
    if (nearest_w < farthest) continue;
    FaceLanes lanes;
    for (int k = 0; k < 3; ++k) {
      lanes.a[k] = float(t.ea[k]), lanes.b[k] = float(t.eb[k]), lanes.x[k] = float(t.ex[k] - px0), lanes.y[k] = float(t.ey[k] - py0);
      lanes.radius[k] = float(t.radius[k]), lanes.owns_zero[k] = t.owns_zero[k];
    }
    lanes.wa = float(t.wa), lanes.wb = float(t.wb), lanes.wc = float(t.wc + t.wa * px0 + t.wb * py0);
    lanes.nearest_w = nearest_w;
    const int xa = std::max(t.x0, px0), xb = std::min(t.x1, px1), ya = std::max(t.y0, py0), yb = std::min(t.y1, py1);
    rasterize_face(lanes, bin_faces_[i], xa - px0, xb - px0, ya - py0, yb - py0, tile_, active, pixel_far.data(), sx.data(),
                   sy.data(), rays, inv_depth, face);
  }
}

float ScreenMesh::depth_at(uint32_t f, double sx, double sy) const {
  const Face& face = faces_[f];
  return float(1 / (face.wa * sx + face.wb * sy + face.wc));
}

void ScreenMesh::barycentrics_at(uint32_t f, double sx, double sy, float& u, float& v) const {
  const Face& face = faces_[f];
  u = v = 0;
  double e[3];
  for (int k = 0; k < 3; ++k) e[k] = std::max(0.0, face.ea[k] * (sx - face.ex[k]) + face.eb[k] * (sy - face.ey[k]));
  // Corner i's image-space weight is the edge opposite it (edge k runs corner k to k + 1);
  // dividing by the corners' depths makes the weights those of the point on the face.
  const double w0 = e[1] * face.inv_z[0], w1 = e[2] * face.inv_z[1], w2 = e[0] * face.inv_z[2];
  const double sum = w0 + w1 + w2;
  if (sum > 0) u = float(w1 / sum), v = float(w2 / sum);
}

}  // namespace edgebench::render
