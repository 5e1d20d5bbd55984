// Topology, orientation and sequence quality.
#include "edgebench/metrics/mesh_quality.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "edgebench/core/face_normals.h"
#include "edgebench/metrics/geometry.h"
#include "edgebench/tokenizer/grammar.h"

namespace edgebench {

std::optional<double> normal_agreement(const Mesh& m, const std::vector<float>& reference) {
  std::vector<float> centroids;  // n x 6: centroid and unit face normal
  std::vector<double> normals, twice_area;
  const double zero[3] = {0, 0, 0};
  face_normals(m, zero, normals, &twice_area);
  for (size_t f = 0; f < m.face_count(); ++f) {
    if (twice_area[f] == 0) continue;  // no direction: not compared
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &m.positions[3 * size_t(m.faces[3 * f + k])];
    for (int a = 0; a < 3; ++a) centroids.push_back(float((p[0][a] + p[1][a] + p[2][a]) / 3.0));
    for (int a = 0; a < 3; ++a) centroids.push_back(float(normals[3 * f + a]));
  }
  if (centroids.empty() || reference.empty()) return std::nullopt;
  std::vector<size_t> index;
  std::vector<double> dist2;
  nearest_points(reference, centroids, index, dist2);
  size_t agree = 0;
  for (size_t i = 0; i < index.size(); ++i) {
    double dot = 0;
    for (int a = 0; a < 3; ++a) dot += double(centroids[6 * i + 3 + a]) * reference[6 * index[i] + 3 + a];
    agree += dot > 0;
  }
  return double(agree) / double(index.size());
}

SequenceQuality sequence_quality(std::span<const int32_t> tokens, int bins) {
  SequenceQuality q;
  const ValidationResult v = validate_sequence(tokens, bins, false);
  q.valid = v.valid;
  q.decodable = v.valid && v.faces > 0;
  if (!v.valid) q.first_error = v.error_index, q.error = v.reason;
  for (int32_t t : tokens) q.tokens += t != token::kBos && t != token::kEos && t != token::kPad;
  q.faces = v.faces;
  q.subsequences = v.subsequences;
  return q;
}

}  // namespace edgebench
