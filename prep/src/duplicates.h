// Which earlier sample an input's mesh duplicates (prep's dedupe, in a run and across merged
// parts): the same quantized triangles (content hash), or with near duplicates on, the same
// shape (same_shape: a copy another tool re-quantized, such as a gltfpack or Draco GLB of a
// mesh already in the run). The first mesh added wins; lookups are in input order, so the
// answer does not depend on threads.
#pragma once
#include <array>
#include <string>
#include <unordered_map>
#include <vector>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::prep {

class DuplicateIndex {
 public:
  struct Kept {
    std::string uid, content_hash;
  };
  explicit DuplicateIndex(bool near_duplicates) : near_(near_duplicates) {}

  // The kept sample `content_hash`/`shape` duplicates, or null. `shape` may be empty (records
  // of runs before shapes were recorded): then only the hash counts. Cost: a hash lookup, and
  // with near duplicates 27 x (6% of the faces + 1) more, each comparing the kept meshes of
  // that face count whose centroid is in that 8-bin cell.
  const Kept* find(const std::string& content_hash, const std::vector<double>& shape) const;
  void add(const std::string& content_hash, const std::vector<double>& shape, const std::string& uid);

 private:
  using Key = std::array<long, 4>;  // faces, centroid cell x, y, z
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  bool near_;
  std::unordered_map<std::string, Kept> by_hash_;
  std::unordered_map<Key, std::vector<std::pair<ShapeSignature, Kept>>, KeyHash> by_shape_;
};

}  // namespace edgebench::prep
