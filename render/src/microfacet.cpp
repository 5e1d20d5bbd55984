#include "microfacet.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace edgebench::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTableSize = 32, kQuadrature = 32;

double smith_g1(double c, double a2) { return 2 * c / (c + std::sqrt(a2 + (1 - a2) * c * c)); }

// The directional albedo by sampling half vectors from D cos(theta_h): each sample reflects the
// eye about h, and weighs G (v.h) / (nv nh) (the estimator of the integral for that density).
double integrate_albedo(double nv, double alpha) {
  const double a2 = alpha * alpha;
  const double vx = std::sqrt(std::max(0.0, 1 - nv * nv)), vz = nv;  // the eye in the normal's frame, y = 0
  static const auto cosines = [] {
    std::array<double, kQuadrature> c{};
    for (int j = 0; j < kQuadrature; ++j) c[size_t(j)] = std::cos(2 * kPi * (j + 0.5) / kQuadrature);
    return c;
  }();
  double sum = 0;
  for (int i = 0; i < kQuadrature; ++i)
    for (int j = 0; j < kQuadrature; ++j) {
      const double xi1 = (i + 0.5) / kQuadrature;
      const double cos2 = (1 - xi1) / (1 + (a2 - 1) * xi1), ch = std::sqrt(cos2), sh = std::sqrt(std::max(0.0, 1 - cos2));
      const double hx = sh * cosines[size_t(j)], hz = ch;  // the half vector's y part never meets the eye (y = 0)
      const double vh = vx * hx + vz * hz;
      if (vh <= 0) continue;
      const double lz = 2 * vh * hz - vz;  // the reflected direction's cosine with the normal
      if (lz <= 0) continue;
      sum += smith_g1(lz, a2) * smith_g1(nv, a2) * vh / (nv * hz);
    }
  return sum / (kQuadrature * kQuadrature);
}

}  // namespace

float ggx_reflection(float nl, float nv, float nh, float alpha) {
  const float a2 = alpha * alpha;
  const float d = nh * nh * (a2 - 1) + 1;
  const float distribution = a2 / (float(kPi) * d * d);
  return distribution * float(smith_g1(nl, a2) * smith_g1(nv, a2)) / (4 * nv);
}

float ggx_directional_albedo(float nv, float alpha) {
  // Entries at nv = (i + 0.5) / 32 and alpha = (j + 0.5) / 32.
  static const auto table = [] {
    std::array<float, kTableSize * kTableSize> t{};
    for (int i = 0; i < kTableSize; ++i)
      for (int j = 0; j < kTableSize; ++j) t[size_t(i * kTableSize + j)] = float(integrate_albedo((i + 0.5) / kTableSize, (j + 0.5) / kTableSize));
    return t;
  }();
  const float x = std::clamp(nv * kTableSize - 0.5f, 0.0f, kTableSize - 1.0f), y = std::clamp(alpha * kTableSize - 0.5f, 0.0f, kTableSize - 1.0f);
  const int i = std::min(int(x), kTableSize - 2), j = std::min(int(y), kTableSize - 2);
  const float fx = x - float(i), fy = y - float(j);
  auto at = [&](int a, int b) { return table[size_t(a * kTableSize + b)]; };
  return (1 - fx) * ((1 - fy) * at(i, j) + fy * at(i, j + 1)) + fx * ((1 - fy) * at(i + 1, j) + fy * at(i + 1, j + 1));
}

}  // namespace edgebench::render
