// Face normals (face_normals.h).
#include "edgebench/core/face_normals.h"

#include <cmath>

namespace edgebench {

template <class T>
void face_normals(const Mesh& mesh, const T degenerate[3], std::vector<T>& normals, std::vector<T>* twice_areas) {
  const size_t F = mesh.face_count();
  normals.resize(3 * F);
  if (twice_areas) twice_areas->resize(F);
  for (size_t f = 0; f < F; ++f) {
    T* n = &normals[3 * f];
    face_cross(mesh.positions.data(), &mesh.faces[3 * f], n);
    const T len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (twice_areas) (*twice_areas)[f] = len;
    if (len > 0) {
      n[0] /= len, n[1] /= len, n[2] /= len;
    } else {
      n[0] = degenerate[0], n[1] = degenerate[1], n[2] = degenerate[2];
    }
  }
}

template void face_normals<float>(const Mesh&, const float[3], std::vector<float>&, std::vector<float>*);
template void face_normals<double>(const Mesh&, const double[3], std::vector<double>&, std::vector<double>*);

}  // namespace edgebench
