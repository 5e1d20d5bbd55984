#include <algorithm>
#include <cmath>

#include "edgebench/core/random.h"
#include "edgebench/core/sample.h"

namespace edgebench {

std::vector<float> sample_surface(const Mesh& mesh, size_t n, uint64_t seed) {
  const size_t F = mesh.face_count();
  std::vector<float> out(6 * n, 0.0f);
  if (F == 0 || n == 0) return out;
  std::vector<double> cumulative(F);
  std::vector<double> normals(3 * F);
  double total = 0;
  for (size_t f = 0; f < F; ++f) {
    const float* a = &mesh.positions[3 * size_t(mesh.faces[3 * f])];
    const float* b = &mesh.positions[3 * size_t(mesh.faces[3 * f + 1])];
    const float* c = &mesh.positions[3 * size_t(mesh.faces[3 * f + 2])];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    double* nrm = &normals[3 * f];
    nrm[0] = u[1] * v[2] - u[2] * v[1];
    nrm[1] = u[2] * v[0] - u[0] * v[2];
    nrm[2] = u[0] * v[1] - u[1] * v[0];
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (len > 0) nrm[0] /= len, nrm[1] /= len, nrm[2] /= len;
    total += len / 2;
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
