#include <algorithm>
#include <cmath>

#include "edgebench/core/face_normals.h"
#include "edgebench/core/random.h"
#include "edgebench/core/sample.h"

namespace edgebench {

std::vector<float> sample_surface(const Mesh& mesh, size_t n, uint64_t seed) {
  const size_t F = mesh.face_count();
  std::vector<float> out(6 * n, 0.0f);
  if (F == 0 || n == 0) return out;
  std::vector<double> normals, twice_area;
  const double zero[3] = {0, 0, 0};
  face_normals(mesh, zero, normals, &twice_area);
  std::vector<double> cumulative(F);
  double total = 0;
  for (size_t f = 0; f < F; ++f) {
    total += twice_area[f] / 2;
    cumulative[f] = total;
  }
  Random rng(seed);
  for (size_t i = 0; i < n; ++i) {
    size_t f;
    if (total > 0) {
      const double t = rng.uniform() * total;
      f = size_t(std::upper_bound(cumulative.begin(), cumulative.end(), t) - cumulative.begin());
      f = std::min(f, F - 1);
    } else {
      f = rng.below(F);
    }
    // Uniform point in the triangle: sqrt trick on two uniforms.
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    float* p = &out[6 * i];
    for (int k = 0; k < 3; ++k) {
      p[k] = float(wa * mesh.positions[3 * size_t(mesh.faces[3 * f]) + k] +
                   wb * mesh.positions[3 * size_t(mesh.faces[3 * f + 1]) + k] +
                   wc * mesh.positions[3 * size_t(mesh.faces[3 * f + 2]) + k]);
      p[3 + k] = float(normals[3 * f + k]);
    }
  }
  return out;
}

}  // namespace edgebench
