// What BPT's and DeepMesh's encoder and decoder share: the numbering of a code's levels
// (get_block_representation's): level l's ids start after every coarser level's, and a
// vertex's id at one level is its three digits there in mixed radix, x slowest.
#pragma once
#include <array>
#include <cstdint>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::detail {

// The first code of `level` (level == code.levels: the patch-start range).
inline int32_t level_base(const PatchCode& code, int level) {
  int32_t base = 0;
  for (int l = 0; l < level; ++l) base += code.sizes[l] * code.sizes[l] * code.sizes[l];
  return base;
}

// A coordinate's digit at `level` is (q / digit_divisor) % sizes[level].
inline int32_t digit_divisor(const PatchCode& code, int level) {
  int32_t d = 1;
  for (int l = level + 1; l < code.levels; ++l) d *= code.sizes[l];
  return d;
}

// The codes of vertex q at every level, coarsest first (unused levels 0).
inline std::array<int32_t, 3> level_codes(const PatchCode& code, const uint16_t* q) {
  std::array<int32_t, 3> codes{0, 0, 0};
  for (int l = 0; l < code.levels; ++l) {
    const int32_t s = code.sizes[l], div = digit_divisor(code, l);
    int32_t id = 0;
    for (int a = 0; a < 3; ++a) id = id * s + (int32_t(q[a]) / div) % s;
    codes[l] = level_base(code, l) + id;
  }
  return codes;
}

// The inverse: the coordinates of the vertex whose codes are `codes`.
inline void coordinates_of(const PatchCode& code, const std::array<int32_t, 3>& codes, uint16_t q[3]) {
  q[0] = q[1] = q[2] = 0;
  for (int l = 0; l < code.levels; ++l) {
    int32_t id = codes[l] - level_base(code, l);
    const int32_t s = code.sizes[l], div = digit_divisor(code, l);
    for (int a = 2; a >= 0; --a) q[a] = uint16_t(q[a] + (id % s) * div), id /= s;
  }
}

}  // namespace edgebench::detail
