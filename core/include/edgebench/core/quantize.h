// EdgeRunner normalization and quantization (SPEC 1).
#pragma once
#include "edgebench/core/clean.h"
#include "edgebench/core/mesh.h"
#include "edgebench/core/orient.h"
#include "edgebench/core/similarity.h"

namespace edgebench {

// The bounding-box centre before scaling and the factor (p - center) is multiplied by.
using Normalization = Similarity;

// Centres on the bounding-box centre and scales so the longest side is 2 * bound.
// A mesh of zero extent is only centred. Cost: two passes over the positions.
Normalization normalize_mesh(Mesh& mesh, double bound = 0.95);

// q = min(int((x + 1) * bins / 2), bins - 1) in float32 (SPEC 1). Throws MeshError when a
// coordinate lies below -1 (a negative bin is an error, never clamped).
int quantize_coordinate(float x, int bins);
float dequantize_coordinate(int q, int bins);

// Quantizes positions in [-1, 1], merges vertices that share a bin, drops faces that collapse
// and faces that become duplicates, and unreferenced vertices. Vertex order is first occurrence.
QuantizedMesh quantize_mesh(const Mesh& mesh, int bins, CleanReport* report = nullptr);

// Quantization merged vertices or dropped faces (so components may have closed up); false: the
// quantized mesh has the float mesh's topology, vertex for vertex.
inline bool quantization_merged(const CleanReport& r) {
  return r.welded_vertices + r.degenerate_faces + r.duplicate_faces + r.unreferenced_vertices > 0;
}

// Bin centres back to float positions.
Mesh dequantize_mesh(const QuantizedMesh& mesh);

struct PrepareOptions {
  double bound = 0.95;
  int bins = 512;
  OrientMode orient = OrientMode::Keep;  // after cleaning (orient.h); prep's default is outward
};

struct PreparedMesh {
  QuantizedMesh quantized;
  Mesh welded;               // cleaned float mesh before normalization (AMT's input)
  Normalization normalization;
  CleanReport clean;         // before quantization
  CleanReport requantize;    // what quantization collapsed
  size_t flipped_by_orient = 0;          // faces orient reversed before normalization
  size_t flipped_after_quantization = 0; // faces of closed parts quantization closed up, turned outward
};

// The reference preparation (SPEC 1): weld identical positions, drop degenerate and duplicate
// faces, orient (options.orient; keep by default), normalize, quantize, merge equal bins, drop
// collapsed and duplicate faces; with outward, closed parts that quantization closed up are
// turned outward too (turn_closed_components_outward).
PreparedMesh prepare_mesh(Mesh mesh, const PrepareOptions& options = {});

}  // namespace edgebench
