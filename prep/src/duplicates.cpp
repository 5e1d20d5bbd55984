#include "duplicates.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

size_t DuplicateIndex::KeyHash::operator()(const Key& k) const {
  size_t h = 1469598103934665603ull;
  for (long v : k) h = (h ^ size_t(v)) * 1099511628211ull;
  return h;
}

const DuplicateIndex::Kept* DuplicateIndex::find(const std::string& content_hash, const std::vector<double>& shape) const {
  if (const auto it = by_hash_.find(content_hash); it != by_hash_.end()) return &it->second;
  ShapeSignature s;
  if (!near_ || !as_signature(shape, s)) return nullptr;
  const long faces = long(s[0]), slack = long(std::ceil(std::max(kMinFaceSlack, kFaceShare * s[0] / (1 - kFaceShare))));
  for (long f = faces - slack; f <= faces + slack; ++f)
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = by_shape_.find({f, cell(s[3]) + dx, cell(s[4]) + dy, cell(s[5]) + dz});
          if (it == by_shape_.end()) continue;
          for (const auto& [kept_shape, kept] : it->second)
            if (same_shape(kept_shape, s)) return &kept;
        }
  return nullptr;
}

void DuplicateIndex::add(const std::string& content_hash, const std::vector<double>& shape, const std::string& uid) {
  const auto [it, added] = by_hash_.emplace(content_hash, Kept{uid, content_hash});
  ShapeSignature s;
  if (added && as_signature(shape, s)) by_shape_[{long(s[0]), cell(s[3]), cell(s[4]), cell(s[5])}].emplace_back(s, it->second);
}

}  // namespace edgebench::prep
