// Every knob of `edgebench prep`, with its default. A config file (TOML or JSON) may set any
// subset; the effective config is written into index.json.
#pragma once
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "edgebench/core/quantize.h"
#include "edgebench/prep/filters.h"

namespace edgebench {

struct PrepConfig {
  PrepareOptions prepare;              // bound 0.95, 512 bins (SPEC 1)
  size_t min_faces = 1;                // after cleaning and quantization
  size_t max_faces = 4000;
  std::string tokenizer = "edgerunner";
  size_t points = 8192;                // surface samples per sample (xyz + normal)
  int augment = 0;                     // augmented variants per mesh, besides the original (variant 0)
  double scale_bound_min = 0.75;       // augmentation: normalization bound drawn in [min, max]
  double scale_bound_max = 0.95;
  int rotation_step_degrees = 30;      // augmentation: azimuth about +Y, a multiple of this in [0, 360)
  double decimate_probability = 0.5;   // augmentation: quadric decimation, for meshes of at least
  size_t decimate_min_faces = 200;     //   decimate_min_faces, to a target in [max(100, F/4), F)
  std::string orient = "outward";      // keep | consistent | outward (docs/PREP.md, "Orientation")
  size_t self_intersection_budget = 0; // > 0: count self-intersecting face pairs up to this (CGAL)
  int64_t max_self_intersections = -1; // >= 0: refuse inputs with more pairs (counts up to this + 1)
  bool dedupe = true;                  // drop later meshes with the same quantized triangles
  bool near_duplicates = true;         // dedupe also drops meshes within near_duplicate_bins of a kept one
  double near_duplicate_bins = 1.5;    // symmetric Hausdorff distance of the quantized surfaces, in bins
  std::vector<std::string> dedupe_against;  // finished prep outputs whose samples count as kept (in this order)
  bool write_mesh = true;              // KEY.mesh.ply beside the tokens
  size_t shard_max_samples = 1000;     // a shard is closed after the input that reaches either limit
  uint64_t shard_max_bytes = 512ull << 20;
  uint64_t max_file_bytes = 512ull << 20;  // inputs above this are refused before loading
  size_t max_input_faces = 5'000'000;      // triangles in the file, before cleaning
  bool follow_symlinks = false;            // read symlinks in the input folder that lead out of it
  std::vector<FilterRule> filters;         // rules on metadata, names and measures (filters.h)
  uint64_t seed = 0;
};

// Applies the keys of a JSON object (same names as the fields; "bound" and "bins" for prepare),
// adding their names to `given` if not null. Throws MeshError naming `source` for invalid JSON,
// an unknown key or a bad value.
void apply_prep_config_json(PrepConfig& config, const std::string& json_text, const std::string& source,
                            std::set<std::string>* given = nullptr);
// A `.toml` file is TOML (top-level keys, the same names), anything else JSON. Throws MeshError
// naming the file (and line:column for TOML syntax errors). The keys it sets go into `given`.
PrepConfig load_prep_config(const std::string& path, std::set<std::string>* given = nullptr);
// The JSON text of a TOML document (what load_prep_config feeds apply_prep_config_json).
std::string prep_config_toml_as_json(const std::string& toml_text, const std::string& source);
std::string prep_config_json(const PrepConfig& config);  // every key, pretty-printed
void check_prep_config(const PrepConfig& config);        // throws MeshError for impossible values

}  // namespace edgebench
