// Comparing two meshes as multisets of coordinate triangles.
#include <algorithm>
#include <array>

#include "edgebench/core/random.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {
namespace {

using Triangle = std::array<uint64_t, 3>;

std::vector<Triangle> triangles(const QuantizedMesh& m, bool oriented) {
  std::vector<Triangle> out(m.face_count());
  auto key = [&](uint32_t v) {
    const uint16_t* c = &m.coords[3 * size_t(v)];
    return uint64_t(c[0]) << 32 | uint64_t(c[1]) << 16 | c[2];
  };
  for (size_t f = 0; f < out.size(); ++f) {
    Triangle t{key(m.faces[3 * f]), key(m.faces[3 * f + 1]), key(m.faces[3 * f + 2])};
    if (oriented) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    else std::sort(t.begin(), t.end());
    out[f] = t;
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

uint64_t content_hash(const QuantizedMesh& m) {
  const std::vector<Triangle> t = triangles(m, false);
  return fnv1a(std::string_view(reinterpret_cast<const char*>(t.data()), t.size() * sizeof(Triangle)));
}

bool same_triangles(const QuantizedMesh& a, const QuantizedMesh& b, bool oriented) {
  if (a.face_count() != b.face_count()) return false;
  return triangles(a, oriented) == triangles(b, oriented);
}

}  // namespace edgebench
