// Which earlier sample an input's mesh duplicates (prep's dedupe, in a run and across merged
// parts): the same quantized triangles (content hash), or with near duplicates on, the same
// shape (same_shape: a copy another tool re-quantized, such as a gltfpack or Draco GLB of a
// mesh already in the run). The first mesh added wins; lookups are in input order, so the
// answer does not depend on threads.
#pragma once
#include <map>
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
  // with near duplicates a scan of the kept meshes with about as many faces.
  const Kept* find(const std::string& content_hash, const std::vector<double>& shape) const;
  void add(const std::string& content_hash, const std::vector<double>& shape, const std::string& uid);

 private:
  bool near_;
  std::unordered_map<std::string, Kept> by_hash_;
  std::multimap<double, std::pair<ShapeSignature, Kept>> by_faces_;
};

}  // namespace edgebench::prep
