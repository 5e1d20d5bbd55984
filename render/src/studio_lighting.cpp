#include "studio_lighting.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vec3f.h"

namespace edgebench::render {
namespace {

constexpr int kSkyRays = 16;         // per lattice point and side: one Embree packet
constexpr uint32_t kMaxDivisions = 255;
constexpr float kRayOffset = 2e-5f;  // along the side's normal, in render-frame units (the object is 1 across)

uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A rotation of the sky directions in [0, 1) from the point's position rounded to 1e-5, so
// that the faces sharing an edge or corner draw the same directions there (no seam).
float rotation_of(Vec3f p, bool back) {
  uint64_t h = back ? 0x51ED27u : 0x2545F491u;
  for (float c : {p.x, p.y, p.z}) h = mix64(h ^ uint64_t(int64_t(std::llround(double(c) * 1e5))));
  return float(h >> 40) * (1.0f / 16777216.0f);
}

size_t points_of(uint32_t n) { return size_t(n + 1) * (n + 2) / 2; }

}  // namespace

SurfaceLighting::SurfaceLighting(const Mesh& mesh, const EmbreeScene& bvh, const float* unit_normals,
                                 const std::vector<float>& shading_normals, const StudioLights& lights, double cell)
    : mesh_(mesh), bvh_(bvh), unit_normals_(unit_normals), shading_normals_(shading_normals),
      key_(unit({lights.key_direction[0], lights.key_direction[1], lights.key_direction[2]})) {
  const size_t faces = mesh.face_count();
  divisions_.resize(faces);
  offset_.resize(faces + 1);
  std::vector<float> longest(faces);
  for (size_t f = 0; f < faces; ++f) {
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &mesh.positions[3 * size_t(mesh.faces[3 * f + k])];
    float l = 0;
    for (int k = 0; k < 3; ++k) {
      const float* a = p[k];
      const float* b = p[(k + 1) % 3];
      l = std::max(l, std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
    }
    longest[f] = l;
  }
  // The spacing doubles until the lattice fits its cap (or every face has only its corners).
  for (double spacing = cell > 0 ? cell : 1.0 / 192;; spacing *= 2) {
    uint64_t total = 0;
    bool finest = true;
    for (size_t f = 0; f < faces; ++f) {
      const double n = std::ceil(double(longest[f]) / spacing);
      divisions_[f] = uint16_t(std::clamp(n, 1.0, double(kMaxDivisions)));
      finest = finest && divisions_[f] == 1;
      offset_[f] = total;
      total += 2 * points_of(divisions_[f]);
    }
    offset_[faces] = total;
    if (total <= kMaxLatticePoints || finest) break;
  }
  points_.resize(offset_[faces]);
  state_ = std::make_unique<std::atomic<uint8_t>[]>(offset_[faces]);
  for (uint64_t i = 0; i < offset_[faces]; ++i) state_[i].store(0, std::memory_order_relaxed);
}

SurfaceLighting::~SurfaceLighting() = default;

// Lattice point (i, j) of face f, i steps toward its 2nd corner and j toward its 3rd, on the
// side `back`: one shadow ray toward the key sun and kSkyRays cosine-distributed rays about the
// shading normal (a golden-angle spiral, rotated per point), from just off the surface.
SurfaceLighting::Point SurfaceLighting::compute(unsigned face, bool back, uint32_t i, uint32_t j) const {
  const uint32_t n = divisions_[face];
  const uint32_t* tri = &mesh_.faces[3 * size_t(face)];
  Vec3f c[3];
  for (int k = 0; k < 3; ++k) std::memcpy(&c[k], &mesh_.positions[3 * size_t(tri[k])], sizeof(Vec3f));
  const float wu = float(i) / float(n), wv = float(j) / float(n), w0 = 1 - wu - wv;
  const Vec3f p = w0 * c[0] + wu * c[1] + wv * c[2];
  const float side = back ? -1.0f : 1.0f;
  const Vec3f ng = side * Vec3f{unit_normals_[3 * face], unit_normals_[3 * face + 1], unit_normals_[3 * face + 2]};
  if (dot(ng, ng) == 0) return {65535, 1};  // zero area: nothing samples it
  Vec3f ns = ng;
  if (!shading_normals_.empty()) {
    Vec3f m[3];
    for (int k = 0; k < 3; ++k) std::memcpy(&m[k], &shading_normals_[3 * size_t(tri[k])], sizeof(Vec3f));
    const Vec3f s = unit(side * (w0 * m[0] + wu * m[1] + wv * m[2]));
    if (dot(s, s) > 0) ns = s;
  }
  const Vec3f origin = p + kRayOffset * ng;
  Point out{0, 0};
  EmbreeScene::ShadowPacket packet;
  // An orthonormal frame about ns (Duff et al. 2017).
  const float sign = std::copysign(1.0f, ns.z);
  const float a = -1.0f / (sign + ns.z), b = ns.x * ns.y * a;
  const Vec3f t1{1 + sign * ns.x * ns.x * a, sign * b, -sign * ns.x}, t2{b, sign + ns.y * ns.y * a, -ns.y};
  // The spiral's k-th direction in the frame, turned by the point's rotation (one sincos a point).
  static const struct Spiral {
    float x[kSkyRays], y[kSkyRays], z[kSkyRays];
    Spiral() {
      for (int k = 0; k < kSkyRays; ++k) {
        const double u1 = (k + 0.5) / kSkyRays, r = std::sqrt(u1), phi = 2 * 3.14159265358979 * (k * 0.6180339887);
        x[k] = float(r * std::cos(phi)), y[k] = float(r * std::sin(phi)), z[k] = float(std::sqrt(1 - u1));
      }
    }
  } spiral;
  const float rotation = 6.2831853f * rotation_of(p, back), cr = std::cos(rotation), sr = std::sin(rotation);
  uint8_t below[kSkyRays] = {};
  for (int k = 0; k < kSkyRays; ++k) {
    const float x = cr * spiral.x[k] - sr * spiral.y[k], y = sr * spiral.x[k] + cr * spiral.y[k];
    const Vec3f d = x * t1 + y * t2 + spiral.z[k] * ns;
    below[k] = dot(d, ng) <= 0;  // into the surface itself: the face occludes it
    packet.org_x[k] = origin.x, packet.org_y[k] = origin.y, packet.org_z[k] = origin.z;
    packet.dir_x[k] = d.x, packet.dir_y[k] = d.y, packet.dir_z[k] = d.z;
  }
  bvh_.occluded16(packet, kSkyRays);
  int open = 0;
  for (int k = 0; k < kSkyRays; ++k) open += !below[k] && !packet.blocked[k];
  out.environment = uint16_t(std::lround(65535.0 * open / kSkyRays));
  if (dot(ng, key_) > 0) {
    const float from[3] = {origin.x, origin.y, origin.z}, toward[3] = {key_.x, key_.y, key_.z};
    out.key = !bvh_.occluded1(from, toward);
  }
  return out;
}

SurfaceLighting::Point SurfaceLighting::point(unsigned face, bool back, uint32_t i, uint32_t j) const {
  const uint32_t n = divisions_[face];
  // Row j starts after rows 0..j-1 of n + 1, n, ... points: j (2 n + 3 - j) / 2.
  const uint64_t index = offset_[face] + (back ? points_of(n) : 0) + uint64_t(j) * (2 * uint64_t(n) + 3 - j) / 2 + i;
  uint8_t state = state_[index].load(std::memory_order_acquire);
  if (state == 2) return points_[index];
  const Point value = compute(face, back, i, j);
  // Publish when no other thread is computing it; else keep this (equal) value to ourselves.
  if (state == 0 && state_[index].compare_exchange_strong(state, 1, std::memory_order_acq_rel)) {
    points_[index] = value;
    state_[index].store(2, std::memory_order_release);
  }
  return value;
}

void SurfaceLighting::at(unsigned face, bool back, float u, float v, float& key_visible, float& environment_visible) const {
  const uint32_t n = divisions_[face];
  float a = std::max(u, 0.0f) * float(n), b = std::max(v, 0.0f) * float(n);
  if (a + b > float(n)) {  // rounding past the far edge
    const float s = float(n) / (a + b);
    a *= s, b *= s;
  }
  const uint32_t i = std::min(uint32_t(a), n - 1), j = std::min(uint32_t(b), n - 1 - std::min(uint32_t(a), n - 1));
  const float fa = a - float(i), fb = b - float(j);
  uint32_t ci[3], cj[3];
  float w[3];
  if (fa + fb <= 1) {
    ci[0] = i, cj[0] = j, w[0] = 1 - fa - fb;
    ci[1] = i + 1, cj[1] = j, w[1] = fa;
    ci[2] = i, cj[2] = j + 1, w[2] = fb;
  } else {
    ci[0] = i + 1, cj[0] = j, w[0] = 1 - fb;
    ci[1] = i, cj[1] = j + 1, w[1] = 1 - fa;
    ci[2] = i + 1, cj[2] = j + 1, w[2] = fa + fb - 1;
  }
  float key = 0, sky = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(w[k] > 0) || ci[k] + cj[k] > n) continue;
    const Point p = point(face, back, ci[k], cj[k]);
    key += w[k] * float(p.key), sky += w[k] * float(p.environment) * (1.0f / 65535.0f);
  }
  key_visible = std::clamp(key, 0.0f, 1.0f), environment_visible = std::clamp(sky, 0.0f, 1.0f);
}

}  // namespace edgebench::render
