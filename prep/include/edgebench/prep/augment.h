// EdgeRunner's augmentation recipe (SPEC 9): scale (normalization bound), rotation about the
// vertical axis (+Y), quadric decimation. Every draw comes from derive_seed(seed, uid, variant).
#pragma once
#include <string>
#include <string_view>

#include "edgebench/core/mesh.h"
#include "edgebench/prep/config.h"

namespace edgebench {

struct Augmentation {
  int variant = 0;              // 0 = the original mesh, never augmented
  double bound = 0.95;
  int azimuth_degrees = 0;
  size_t decimate_target = 0;   // 0 = no decimation
  std::string decimate_note;    // why a drawn decimation was not applied
};

Augmentation draw_augmentation(const PrepConfig& config, std::string_view uid, int variant, size_t faces);

// Decimates (if drawn) then rotates the welded, cleaned float mesh. Normalization comes after.
void apply_augmentation(Mesh& mesh, Augmentation& augmentation);

// Quadric edge-collapse decimation (OpenMesh's Decimater with ModQuadric) down to about
// `target` faces. Returns false, leaving the mesh unchanged, when OpenMesh cannot represent it
// (non-manifold edges or vertices) and fills `why`.
bool decimate_mesh(Mesh& mesh, size_t target, std::string& why);

}  // namespace edgebench
