// A quantized mesh's shape in a few numbers, for finding re-compressed copies (a GLB that
// gltfpack or Draco quantized again lands up to a bin away from its source, so its triangles,
// and content_hash, differ while the shape does not).
#include <algorithm>
#include <cmath>

#include "edgebench/core/face_normals.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {
namespace {

constexpr int kPairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};  // xx yy zz xy xz yz

}  // namespace

ShapeSignature shape_signature(const QuantizedMesh& m) {
  ShapeSignature s{};
  s[0] = double(m.face_count()), s[1] = double(m.vertex_count());
  if (m.face_count() == 0) return s;
  double area = 0, first[3] = {0, 0, 0}, second[6] = {0, 0, 0, 0, 0, 0};
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < m.coords.size(); ++i) lo[i % 3] = std::min(lo[i % 3], double(m.coords[i])), hi[i % 3] = std::max(hi[i % 3], double(m.coords[i]));
  for (size_t f = 0; f < m.face_count(); ++f) {
    double p[3][3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][c] = m.coords[3 * size_t(m.faces[3 * f + k]) + c];
    double n[3];
    face_cross(m.coords.data(), &m.faces[3 * f], n);
    const double a = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    area += a;
    // Exact area-weighted moments of a triangle: E[x] = mean of corners, E[xy] = (sum_k x_k y_k
    // + (sum x)(sum y)) / 12.
    double sum[3];
    for (int c = 0; c < 3; ++c) sum[c] = p[0][c] + p[1][c] + p[2][c], first[c] += a * sum[c] / 3;
    for (int q = 0; q < 6; ++q) {
      const int x = kPairs[q][0], y = kPairs[q][1];
      second[q] += a * (p[0][x] * p[0][y] + p[1][x] * p[1][y] + p[2][x] * p[2][y] + sum[x] * sum[y]) / 12;
    }
  }
  s[2] = area;
  const double w = area > 0 ? 1 / area : 0;
  double mean[3];
  for (int c = 0; c < 3; ++c) mean[c] = s[3 + c] = first[c] * w;
  for (int q = 0; q < 6; ++q) s[6 + q] = second[q] * w - mean[kPairs[q][0]] * mean[kPairs[q][1]];  // central
  for (int c = 0; c < 3; ++c) s[12 + c] = lo[c], s[15 + c] = hi[c];
  return s;
}

bool same_shape(const ShapeSignature& a, const ShapeSignature& b, double bins) {
  // Faces that quantization collapses differ between copies (thin triangles: 6 of 322 in one
  // glTF-Transform copy of a development-corpus mesh).
  auto near_count = [](double x, double y) { return std::abs(x - y) <= std::max(2.0, 0.03 * std::max(x, y)); };
  // Vertex counts are not compared: a re-encoded copy may split vertices the source shares
  // (Draco does), which the weld before quantization does not always join again.
  if (!near_count(a[0], b[0])) return false;
  if (std::abs(a[2] - b[2]) > 0.03 * std::max(a[2], b[2])) return false;
  for (int i = 3; i < 6; ++i)
    if (std::abs(a[i] - b[i]) > bins) return false;
  for (int i = 12; i < 18; ++i)
    if (std::abs(a[i] - b[i]) > bins) return false;
  // Moments move by about (spread) x (displacement): compared as standard deviations.
  double spread = 0;
  for (int i = 6; i < 9; ++i) {
    const double sa = std::sqrt(std::max(a[i], 0.0)), sb = std::sqrt(std::max(b[i], 0.0));
    if (std::abs(sa - sb) > bins) return false;
    spread += std::max(sa, sb);
  }
  for (int i = 9; i < 12; ++i)
    if (std::abs(a[i] - b[i]) > 2 * bins * spread) return false;
  return true;
}

}  // namespace edgebench
