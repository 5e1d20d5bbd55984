#include "duplicates.h"

#include <algorithm>

namespace edgebench::prep {
namespace {

bool as_signature(const std::vector<double>& shape, ShapeSignature& s) {
  if (shape.size() != s.size()) return false;
  std::copy(shape.begin(), shape.end(), s.begin());
  return true;
}

}  // namespace

const DuplicateIndex::Kept* DuplicateIndex::find(const std::string& content_hash, const std::vector<double>& shape) const {
  if (const auto it = by_hash_.find(content_hash); it != by_hash_.end()) return &it->second;
  ShapeSignature s;
  if (!near_ || !as_signature(shape, s)) return nullptr;
  const double faces = s[0], slack = std::max(1.0, 0.01 * faces);
  for (auto it = by_faces_.lower_bound(faces - slack); it != by_faces_.end() && it->first <= faces + slack; ++it)
    if (same_shape(it->second.first, s)) return &it->second.second;
  return nullptr;
}

void DuplicateIndex::add(const std::string& content_hash, const std::vector<double>& shape, const std::string& uid) {
  const auto [it, added] = by_hash_.emplace(content_hash, Kept{uid, content_hash});
  ShapeSignature s;
  if (added && as_signature(shape, s)) by_faces_.emplace(s[0], std::make_pair(s, it->second));
}

}  // namespace edgebench::prep
