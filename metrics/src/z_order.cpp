#include "z_order.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace edgebench::detail {
namespace {

constexpr int kStepsBits = 21;
constexpr int kDigitBits = 11;
constexpr uint64_t kDigits = uint64_t(1) << kDigitBits;

// Spreads the low 21 bits of v to every third bit.
uint64_t spread_bits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffff;
  v = (v | v << 16) & 0x1f0000ff0000ff;
  v = (v | v << 8) & 0x100f00f00f00f00f;
  v = (v | v << 4) & 0x10c30c30c30c30c3;
  v = (v | v << 2) & 0x1249249249249249;
  return v;
}

}  // namespace

void sort_in_z_order(const std::vector<float>& cloud, std::vector<uint32_t>& which) {
  const size_t m = which.size();
  if (m < 2) return;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = INFINITY, hi[k] = -INFINITY;
  for (uint32_t i : which)
    for (int k = 0; k < 3; ++k) {
      const double x = cloud[6 * size_t(i) + size_t(k)];
      if (std::isfinite(x)) lo[k] = std::min(lo[k], x), hi[k] = std::max(hi[k], x);
    }
  double side = 0;
  for (int k = 0; k < 3; ++k) side = std::isfinite(lo[k]) ? std::max(side, hi[k] - lo[k]) : side;
  const double top = double((1 << kStepsBits) - 1), scale = side > 0 ? top / side : 0;
  std::vector<std::pair<uint64_t, uint32_t>> keyed(m), spare(m);
  for (size_t j = 0; j < m; ++j) {
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = (double(cloud[6 * size_t(which[j]) + size_t(k)]) - lo[k]) * scale;  // NaN for a non-finite one
      code |= spread_bits(t >= 0 ? uint64_t(std::min(t, top)) : 0) << k;
    }
    keyed[j] = {code, uint32_t(j)};  // by position in `which`: equal codes keep their order
  }
  if (m < kDigits) {
    std::sort(keyed.begin(), keyed.end());
  } else {
    std::vector<size_t> count(kDigits);
    for (int shift = 0; shift < 3 * kStepsBits; shift += kDigitBits) {  // least significant digit first; each pass stable
      std::fill(count.begin(), count.end(), 0);
      for (const auto& e : keyed) ++count[(e.first >> shift) & (kDigits - 1)];
      size_t at = 0;
      for (size_t& c : count) at += std::exchange(c, at);
      for (const auto& e : keyed) spare[count[(e.first >> shift) & (kDigits - 1)]++] = e;
      keyed.swap(spare);
    }
  }
  std::vector<uint32_t> sorted(m);
  for (size_t j = 0; j < m; ++j) sorted[j] = which[keyed[j].second];
  which.swap(sorted);
}

}  // namespace edgebench::detail
