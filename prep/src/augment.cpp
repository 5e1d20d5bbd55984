#include <cmath>

#include "edgebench/core/random.h"
#include "edgebench/prep/augment.h"

namespace edgebench {

Augmentation draw_augmentation(const PrepConfig& c, std::string_view uid, int variant, size_t faces) {
  Augmentation a;
  a.variant = variant;
  a.bound = c.prepare.bound;
  if (variant == 0) return a;
  Random rng(derive_seed(c.seed, uid, uint64_t(variant), "augment"));
  a.bound = rng.uniform(c.scale_bound_min, c.scale_bound_max);
  a.azimuth_degrees = int(rng.below(uint64_t(360 / c.rotation_step_degrees))) * c.rotation_step_degrees;
  const double coin = rng.uniform();
  if (faces >= c.decimate_min_faces && coin < c.decimate_probability) {
    const size_t lo = std::max<size_t>(100, faces / 4);
    if (lo < faces) a.decimate_target = lo + size_t(rng.below(faces - lo));
  }
  return a;
}

void apply_augmentation(Mesh& mesh, Augmentation& a) {
  if (a.decimate_target > 0 && !decimate_mesh(mesh, a.decimate_target, a.decimate_note)) a.decimate_target = 0;
  if (a.azimuth_degrees == 0) return;
  // Rotation about +Y (the up axis inside the suite), counter-clockwise seen from above.
  const double t = a.azimuth_degrees * M_PI / 180, c = std::cos(t), s = std::sin(t);
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    float* p = &mesh.positions[3 * i];
    const double x = p[0], z = p[2];
    p[0] = float(c * x + s * z);
    p[2] = float(-s * x + c * z);
  }
}

}  // namespace edgebench
