// outside_visibility: orthographic ray casting from directions all around the mesh (Embree).
#include "edgebench/core/outside_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edgebench/core/face_normals.h"
#include "edgebench/core/similarity.h"
#include "edgebench/core/topology.h"
#include "edgebench/core/embree_triangles.h"

namespace edgebench {
namespace {

struct Vec3 {
  double x, y, z;
};
Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return {a.x / n, a.y / n, a.z / n};
}

// `pairs` points of a Fibonacci sphere, each followed by its opposite: opposite directions see
// a flat sheet along the same lines, so a sheet open to both sides counts alike on both.
std::vector<Vec3> view_directions(int pairs) {
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> d;
  for (int i = 0; i < pairs; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / pairs, r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = golden_angle * i;
    const Vec3 p{r * std::cos(phi), r * std::sin(phi), z};
    d.push_back(p);
    d.push_back({-p.x, -p.y, -p.z});
  }
  return d;
}

}  // namespace

FaceVisibility outside_visibility(const Mesh& mesh, const VisibilityOptions& options) {
  FaceVisibility out;
  const size_t F = mesh.face_count();
  out.front.assign(F, 0);
  out.back.assign(F, 0);
  if (F == 0 || options.directions <= 0 || options.resolution <= 0) return out;
  // Into the unit sphere around the box centre, so Embree's float precision is the same for a
  // mesh in millimetres and one in kilometres.
  double lo[3], hi[3];
  bounding_box(mesh, lo, hi);
  const double radius = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!(radius > 0) || !std::isfinite(radius)) return out;
  Similarity to_unit;
  for (int a = 0; a < 3; ++a) to_unit.center[a] = 0.5 * (lo[a] + hi[a]);
  to_unit.scale = 1.0 / radius;
  std::vector<float> positions = mesh.positions;
  apply_map(to_unit, positions, 3);

  // Face normals by the winding (which side a ray sees needs only their direction).
  std::vector<Vec3> normal(F);
  for (size_t f = 0; f < F; ++f) {
    double n[3];
    face_cross(mesh.positions.data(), &mesh.faces[3 * f], n);
    normal[f] = {n[0], n[1], n[2]};
  }
  const EmbreeTriangles scene(positions, mesh.faces);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  const int R = options.resolution;
  const size_t per_direction = size_t(R) * size_t(R);
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (const Vec3& d : view_directions((options.directions + 1) / 2)) {
    const Vec3 helper = std::fabs(d.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 u = normalized(cross(d, helper)), v = cross(d, u);
    for (size_t first = 0; first < per_direction; first += 16) {
      const int lanes = int(std::min<size_t>(16, per_direction - first));
      for (int i = 0; i < 16; ++i) {
        const size_t ray = first + size_t(std::min(i, lanes - 1));
        const double s = (double(ray % size_t(R)) + 0.5) / R * 2 - 1, t = (double(ray / size_t(R)) + 0.5) / R * 2 - 1;
        valid[i] = i < lanes ? -1 : 0;
        rh.ray.org_x[i] = float(s * u.x + t * v.x - 2 * d.x);
        rh.ray.org_y[i] = float(s * u.y + t * v.y - 2 * d.y);
        rh.ray.org_z[i] = float(s * u.z + t * v.z - 2 * d.z);
        rh.ray.dir_x[i] = float(d.x), rh.ray.dir_y[i] = float(d.y), rh.ray.dir_z[i] = float(d.z);
        rh.ray.tnear[i] = 0.0f, rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
        rh.ray.time[i] = 0.0f, rh.ray.mask[i] = ~0u, rh.ray.id[i] = unsigned(i), rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID, rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene.scene(), &context, &rh);
      out.rays += uint64_t(lanes);
      for (int i = 0; i < lanes; ++i) {
        if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        const uint32_t f = rh.hit.primID[i];
        const double facing = dot(normal[f], d);
        if (facing < 0) ++out.front[f];  // the ray runs against the normal: the viewer sees the front
        else if (facing > 0) ++out.back[f];
      }
    }
  }
  return out;
}

std::optional<double> front_facing_share(const FaceVisibility& v, const std::vector<uint8_t>& reversed) {
  uint64_t front = 0, back = 0;
  for (size_t f = 0; f < v.front.size(); ++f) {
    const bool r = !reversed.empty() && reversed[f];
    front += r ? v.back[f] : v.front[f];
    back += r ? v.front[f] : v.back[f];
  }
  if (front + back == 0) return std::nullopt;
  return double(front) / double(front + back);
}

}  // namespace edgebench
