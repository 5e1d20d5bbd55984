// EdgeRunner normalization (bounding-box centre, longest side 2 * bound) and 512-bin quantization.
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "edgebench/core/quantize.h"
#include "edgebench/core/orient.h"

namespace edgebench {

Normalization normalize_mesh(Mesh& mesh, double bound) {
  const Normalization n = box_map(mesh, bound);
  apply_map(n, mesh.positions, 3);
  return n;
}

int quantize_coordinate(float x, int bins) {
  // Float32 arithmetic, as the reference implementation: ((x + 1) * bins) / 2, truncated.
  const float scaled = (x + 1.0f) * float(bins) / 2.0f;
  if (!(scaled >= 0.0f)) throw MeshError("coordinate " + std::to_string(x) + " lies outside [-1, 1]");
  return std::min(int(std::min(scaled, float(bins))), bins - 1);
}

float dequantize_coordinate(int q, int bins) { return float((float(q) + 0.5) / bins * 2 - 1); }

QuantizedMesh quantize_mesh(const Mesh& mesh, int bins, CleanReport* report) {
  if (bins < 2 || bins > 65536) throw MeshError("bins must lie in 2..65536, got " + std::to_string(bins));
  QuantizedMesh q;
  q.bins = bins;
  const size_t n = mesh.vertex_count();
  std::unordered_map<uint64_t, uint32_t> bin_to_vertex;
  bin_to_vertex.reserve(n * 2);
  std::vector<uint32_t> target(n);
  for (size_t i = 0; i < n; ++i) {
    uint64_t key = 0;
    uint16_t c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = uint16_t(quantize_coordinate(mesh.positions[3 * i + a], bins));
      key = key << 16 | c[a];
    }
    auto [it, inserted] = bin_to_vertex.try_emplace(key, uint32_t(q.vertex_count()));
    if (inserted) q.coords.insert(q.coords.end(), c, c + 3);
    target[i] = it->second;
  }
  q.faces.resize(mesh.faces.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i) q.faces[i] = target[mesh.faces[i]];
  CleanReport r = remove_bad_elements(q);
  r.welded_vertices = n - bin_to_vertex.size();
  if (report) *report = r;
  return q;
}

Mesh dequantize_mesh(const QuantizedMesh& q) {
  Mesh m;
  m.positions.resize(q.coords.size());
  for (size_t i = 0; i < q.coords.size(); ++i) m.positions[i] = dequantize_coordinate(q.coords[i], q.bins);
  m.faces = q.faces;
  return m;
}

PreparedMesh prepare_mesh(Mesh mesh, const PrepareOptions& options) {
  validate_mesh(mesh);
  PreparedMesh out;
  out.clean = clean_mesh(mesh);
  if (options.orient != OrientMode::Keep) out.flipped_by_orient = orient_mesh(mesh, options.orient).flipped_faces;
  out.welded = mesh;
  out.normalization = normalize_mesh(mesh, options.bound);
  out.quantized = quantize_mesh(mesh, options.bins, &out.requantize);
  if (options.orient == OrientMode::Outward && quantization_merged(out.requantize)) out.flipped_after_quantization = turn_closed_components_outward(out.quantized);
  return out;
}

}  // namespace edgebench
