#include "duplicates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "edgebench/batch/path_text.h"
#include "edgebench/core/json_number.h"
#include "edgebench/core/text_file.h"
#include "journal.h"
#include "edgebench/load/quantized_mesh_codec.h"

namespace edgebench::prep {
namespace {

// Kept shapes are found by face count and centroid cell: a match lies within 3% of the faces
// and 2 bins of the centroid (same_shape), so in a cell next to its own when cells are wider.
constexpr double kFaceShare = 0.03, kMinFaceSlack = 2;
constexpr double kCellBins = 8;

bool as_signature(const std::vector<double>& shape, ShapeSignature& s) {
  if (shape.size() != s.size()) return false;
  std::copy(shape.begin(), shape.end(), s.begin());
  return true;
}

long cell(double x) { return long(std::floor(x / kCellBins)); }

// Coordinates in bins, so distances are in bins.
Mesh in_bins(const QuantizedMesh& q) {
  Mesh m;
  m.positions.assign(q.coords.begin(), q.coords.end());
  m.faces = q.faces;
  return m;
}

}  // namespace

size_t DuplicateIndex::KeyHash::operator()(const Key& k) const {
  size_t h = 1469598103934665603ull;
  for (long v : k) h = (h ^ size_t(v)) * 1099511628211ull;
  return h;
}

std::optional<DuplicateIndex::Match> DuplicateIndex::find(const std::string& content_hash, const std::vector<double>& shape,
                                                          const std::string& geometry) const {
  if (const auto it = by_hash_.find(content_hash); it != by_hash_.end()) return Match{&kept_[it->second], true, {}};
  ShapeSignature s;
  if (!near_ || geometry.empty() || !as_signature(shape, s)) return std::nullopt;
  std::vector<size_t> candidates;
  const long faces = long(s[0]), slack = long(std::ceil(std::max(kMinFaceSlack, kFaceShare * s[0] / (1 - kFaceShare))));
  for (long f = faces - slack; f <= faces + slack; ++f)
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = by_shape_.find({f, cell(s[3]) + dx, cell(s[4]) + dy, cell(s[5]) + dz});
          if (it == by_shape_.end()) continue;
          for (const auto& [kept_shape, k] : it->second)
            if (same_shape(kept_shape, s) && !kept_[k].geometry.empty()) candidates.push_back(k);
        }
  if (candidates.empty()) return std::nullopt;
  std::sort(candidates.begin(), candidates.end());
  const QuantizedMesh mine = decode_quantized_mesh(geometry, "the mesh to dedupe");
  const Mesh a = in_bins(mine);
  HausdorffOptions o;
  o.stop_above = near_bins_;
  o.good_enough = 0.5 * near_bins_;  // a drop needs "within near_bins", not the exact figure
  for (size_t k : candidates) {
    const QuantizedMesh theirs = decode_quantized_mesh(kept_[k].geometry, "the kept mesh of " + printable_name(kept_[k].uid));
    if (theirs.bins != mine.bins) continue;
    const HausdorffBounds d = surface_hausdorff(a, in_bins(theirs), o);
    if (d.upper <= near_bins_) return Match{&kept_[k], false, d};
  }
  return std::nullopt;
}

void DuplicateIndex::add(const std::string& content_hash, const std::vector<double>& shape, const std::string& uid,
                         const std::string& geometry, const std::string& source) {
  const auto [it, added] = by_hash_.emplace(content_hash, kept_.size());
  if (!added) return;
  kept_.push_back({uid, content_hash, near_ ? geometry : std::string(), source});
  ShapeSignature s;
  if (near_ && as_signature(shape, s)) by_shape_[{long(s[0]), cell(s[3]), cell(s[4]), cell(s[5])}].emplace_back(s, it->second);
}

void add_kept_samples(DuplicateIndex& index, const std::vector<JournalEntry>& entries, const std::string& source) {
  for (const JournalEntry& e : entries)
    for (const SampleRecord& r : e.records)
      if (r.variant == 0) index.add(r.content_hash, r.shape, r.uid, r.geometry, source);
}

void add_dedupe_against(DuplicateIndex& index, const std::vector<std::string>& folders, int bins, double bound) {
  namespace fs = std::filesystem;
  for (const std::string& folder : folders) {
    const fs::path dir(folder);
    if (!fs::exists(dir / "index.json") || !fs::exists(dir / "run.json"))
      throw MeshError("dedupe_against: " + folder + " is not a finished prep output (no index.json)");
    const nlohmann::json run = nlohmann::json::parse(read_whole_file((dir / "run.json").string()), nullptr, false);
    const nlohmann::json config = run.is_object() ? run.value("config", nlohmann::json::object()) : nlohmann::json::object();
    if (json_number_or<int>(config, "bins", 512) != bins || json_number_or<double>(config, "bound", 0.95) != bound)
      throw MeshError("dedupe_against: " + folder + " was quantized with bins " + config.value("bins", nlohmann::json(512)).dump() +
                      " and bound " + config.value("bound", nlohmann::json(0.95)).dump() + ", this run with " +
                      std::to_string(bins) + " and " + nlohmann::json(bound).dump() + ": its meshes cannot be compared");
    add_kept_samples(index, read_journal((dir / "journal.jsonl").string()), folder);
  }
}

std::string duplicate_reason(const DuplicateIndex::Match& m) {
  std::string r = (m.exact ? "exact duplicate of " : "near duplicate of ") + printable_name(m.kept->uid);
  if (!m.kept->source.empty()) r += " (in " + printable_name(m.kept->source) + ")";
  if (!m.exact) {
    char b[96];
    std::snprintf(b, sizeof b, " (symmetric Hausdorff distance %.3f to %.3f bins)", m.distance.lower, m.distance.upper);
    r += b;
  }
  return r;
}

}  // namespace edgebench::prep
