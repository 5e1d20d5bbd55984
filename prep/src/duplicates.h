// Which earlier sample an input's mesh duplicates (prep's dedupe, in a run, across merged parts
// and against `dedupe_against` outputs): the same quantized triangles (content hash: "exact"),
// or with near duplicates on, a surface within `near_bins` of a kept one ("near": a copy
// another tool re-quantized, such as a gltfpack or Draco GLB of a mesh already in the run).
// Near candidates are found by shape signature (same_shape) and dropped only when the
// symmetric Hausdorff distance between the two quantized surfaces is at most `near_bins`
// (surface_hausdorff's upper bound). The earliest kept mesh that qualifies is named; lookups are
// in input order, so the answer does not depend on threads, and a merge of parts gives the
// answers of one run.
#pragma once
#include <array>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "edgebench/core/surface_hausdorff.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::prep {

class DuplicateIndex {
 public:
  struct Kept {
    std::string uid, content_hash;
    std::string geometry;  // encode_quantized_mesh of the kept mesh; empty: near checks impossible
    std::string source;    // the dedupe_against folder it came from; empty: this run
  };
  struct Match {
    const Kept* kept = nullptr;
    bool exact = true;
    HausdorffBounds distance;  // near matches: bins between the two surfaces
  };
  DuplicateIndex(bool near_duplicates, double near_bins) : near_(near_duplicates), near_bins_(near_bins) {}

  // The kept sample `content_hash`/`shape`/`geometry` duplicates, or nullopt. `shape` or
  // `geometry` may be empty (records of earlier versions): then only the hash counts. Cost: a
  // hash lookup; with near duplicates, the signature cells around the shape (27 x (6% of the
  // faces + 1) lookups) and one surface_hausdorff per signature match, earliest kept first.
  std::optional<Match> find(const std::string& content_hash, const std::vector<double>& shape, const std::string& geometry) const;
  void add(const std::string& content_hash, const std::vector<double>& shape, const std::string& uid,
           const std::string& geometry, const std::string& source = {});
  bool near_duplicates() const { return near_; }
  double near_bins() const { return near_bins_; }

 private:
  using Key = std::array<long, 4>;  // faces, centroid cell x, y, z
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  bool near_;
  double near_bins_;
  std::deque<Kept> kept_;  // in the order added (references stay valid)
  std::unordered_map<std::string, size_t> by_hash_;
  std::unordered_map<Key, std::vector<std::pair<ShapeSignature, size_t>>, KeyHash> by_shape_;
};

struct JournalEntry;

// Adds the variant-0 samples of journal entries (a run's own on resume, a part's on merge) as
// kept, in order.
void add_kept_samples(DuplicateIndex& index, const std::vector<JournalEntry>& entries, const std::string& source = {});
// Adds the samples of each `dedupe_against` folder, in the order listed. Each must be a finished
// prep output (index.json) quantized alike (same bins and bound); throws MeshError naming the
// folder otherwise.
void add_dedupe_against(DuplicateIndex& index, const std::vector<std::string>& folders, int bins, double bound);

// The failure-log reason of a match: "exact duplicate of UID" or "near duplicate of UID
// (symmetric Hausdorff distance L to U bins)" (the distance lies in [L, U]: U is what drops it),
// with " (in FOLDER)" for a dedupe_against one.
std::string duplicate_reason(const DuplicateIndex::Match& m);

}  // namespace edgebench::prep
