// surface_hausdorff: branch and bound over pieces of each surface's faces (surface_hausdorff.h).
#include "edgebench/core/surface_hausdorff.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "edgebench/core/embree_triangles.h"

namespace edgebench {
namespace {

struct P3 {
  double x, y, z;
};
P3 operator-(const P3& a, const P3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
P3 operator+(const P3& a, const P3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
P3 operator*(double s, const P3& a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(const P3& a, const P3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(const P3& a) { return std::sqrt(dot(a, a)); }

// Distance from p to triangle abc (the closest-point regions of Ericson, "Real-Time Collision
// Detection" 5.1.5), degenerate triangles included.
double point_triangle_distance(const P3& p, const P3& a, const P3& b, const P3& c) {
  const P3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(ap);
  const P3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return norm(p - (a + (d1 / (d1 - d3)) * ab));
  const P3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return norm(p - (a + (d2 / (d2 - d6)) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0)
    return norm(p - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)));
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // a degenerate triangle outside the cases above: its three edges
    auto segment = [&](const P3& s, const P3& e) {
      const P3 d = e - s;
      const double l = dot(d, d), t = l > 0 ? std::clamp(dot(p - s, d) / l, 0.0, 1.0) : 0.0;
      return norm(p - (s + t * d));
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
  }
  return norm(p - (a + (vb / sum) * ab + (vc / sum) * ac));
}

// A radius Embree may prune with: never below the exact one (float rounding up, a margin).
float query_radius(double r) { return std::isinf(r) ? r > 0 ? INFINITY : 0.0f : std::nextafter(float(r * (1 + 1e-6) + 1e-9), INFINITY); }

// One surface as point queries see it.
class Surface {
 public:
  explicit Surface(const Mesh& m) : m_(m), scene_(m.positions, m.faces) {}
  P3 corner(size_t f, int k) const {
    const float* p = &m_.positions[3 * size_t(m_.faces[3 * f + size_t(k)])];
    return {p[0], p[1], p[2]};
  }
  double distance(const P3& p, unsigned f) const { return point_triangle_distance(p, corner(f, 0), corner(f, 1), corner(f, 2)); }

  // Distance from p to the surface.
  double nearest(const P3& p) const {
    struct State {
      const Surface* s;
      P3 p;
      double best;
    } st{this, p, INFINITY};
    run(p, INFINITY, &st, [](RTCPointQueryFunctionArguments* args) {
      auto* st = static_cast<State*>(args->userPtr);
      const double d = st->s->distance(st->p, args->primID);
      if (d >= st->best) return false;
      st->best = d;
      args->query->radius = query_radius(d);
      return true;
    });
    return st.best;
  }

  // min over faces t of max over the corners q of d(q, t), starting from `bound` (at least the
  // answer): faces that can do better lie within that of the centroid (d(centroid, t) <= the
  // max over the corners, by convexity).
  double one_face_bound(const P3 q[3], double bound) const {
    struct State {
      const Surface* s;
      const P3* q;
      double best;
    } st{this, q, bound};
    run((1.0 / 3) * (q[0] + q[1] + q[2]), bound, &st, [](RTCPointQueryFunctionArguments* args) {
      auto* st = static_cast<State*>(args->userPtr);
      double worst = 0;
      for (int k = 0; k < 3 && worst < st->best; ++k) worst = std::max(worst, st->s->distance(st->q[k], args->primID));
      if (worst >= st->best) return false;
      st->best = worst;
      args->query->radius = query_radius(worst);
      return true;
    });
    return st.best;
  }

 private:
  void run(const P3& at, double radius, void* state, RTCPointQueryFunction f) const {
    RTCPointQuery q;
    q.x = float(at.x), q.y = float(at.y), q.z = float(at.z), q.time = 0, q.radius = query_radius(radius);
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene_.scene(), &q, &context, f, state);
  }
  const Mesh& m_;
  EmbreeTriangles scene_;
};

// Point queries test Embree's float boxes against a float centre: a centre off by a rounding
// could miss a face at exactly the radius. The margin in query_radius covers it for the
// coordinates this is used on (bins up to 2^16 and unit-scale meshes).

struct Piece {
  P3 q[3];
  double d[3];  // distance of each corner to the other surface
};

// Directed: bounds of max over points x of `from` of d(x, to).
HausdorffBounds directed(const Mesh& from, const Surface& to, const HausdorffOptions& o) {
  HausdorffBounds out;
  std::vector<double> vertex_distance(from.vertex_count(), 0);
  std::vector<uint8_t> used(from.vertex_count(), 0);
  for (uint32_t v : from.faces) used[v] = 1;
  for (size_t v = 0; v < from.vertex_count(); ++v) {
    if (!used[v]) continue;
    vertex_distance[v] = to.nearest({from.positions[3 * v], from.positions[3 * v + 1], from.positions[3 * v + 2]});
    out.lower = std::max(out.lower, vertex_distance[v]);
  }
  if (out.lower > o.stop_above) return {out.lower, INFINITY};
  double upper = out.lower;
  size_t pieces = 0;
  std::vector<Piece> stack;
  for (size_t f = 0; f < from.face_count(); ++f) {
    Piece p;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = from.faces[3 * f + size_t(k)];
      p.q[k] = {from.positions[3 * v], from.positions[3 * v + 1], from.positions[3 * v + 2]};
      p.d[k] = vertex_distance[v];
    }
    stack.push_back(p);
    while (!stack.empty()) {
      const Piece t = stack.back();
      stack.pop_back();
      const double longest = std::max({norm(t.q[1] - t.q[0]), norm(t.q[2] - t.q[1]), norm(t.q[0] - t.q[2])});
      const double corner = std::max({t.d[0], t.d[1], t.d[2]});
      const double enough = std::max(out.lower + o.tolerance, o.good_enough);
      double bound = corner + longest / std::sqrt(3.0);
      if (bound > enough) bound = std::min(bound, to.one_face_bound(t.q, bound));
      if (bound <= enough || pieces >= o.max_pieces || longest <= 1e-6 * (1 + corner)) {
        upper = std::max(upper, bound);
        continue;
      }
      ++pieces;
      const P3 m[3] = {0.5 * (t.q[0] + t.q[1]), 0.5 * (t.q[1] + t.q[2]), 0.5 * (t.q[2] + t.q[0])};
      double dm[3];
      for (int k = 0; k < 3; ++k) {
        dm[k] = to.nearest(m[k]);
        out.lower = std::max(out.lower, dm[k]);
      }
      if (out.lower > o.stop_above) return {out.lower, INFINITY};
      stack.push_back({{t.q[0], m[0], m[2]}, {t.d[0], dm[0], dm[2]}});
      stack.push_back({{m[0], t.q[1], m[1]}, {dm[0], t.d[1], dm[1]}});
      stack.push_back({{m[2], m[1], t.q[2]}, {dm[2], dm[1], t.d[2]}});
      stack.push_back({{m[0], m[1], m[2]}, {dm[0], dm[1], dm[2]}});
    }
  }
  out.upper = std::max(upper, out.lower);
  return out;
}

}  // namespace

HausdorffBounds surface_hausdorff(const Mesh& a, const Mesh& b, const HausdorffOptions& o) {
  if (a.face_count() == 0 || b.face_count() == 0)
    return a.face_count() == b.face_count() ? HausdorffBounds{} : HausdorffBounds{INFINITY, INFINITY};
  const Surface sa(a), sb(b);
  const HausdorffBounds ab = directed(a, sb, o);
  if (ab.lower > o.stop_above) return {ab.lower, INFINITY};
  const HausdorffBounds ba = directed(b, sa, o);
  return {std::max(ab.lower, ba.lower), std::max(ab.upper, ba.upper)};
}

}  // namespace edgebench
