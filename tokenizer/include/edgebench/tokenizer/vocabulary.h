// EdgeRunner model ids (SPEC 2). Every file the suite writes holds these ids.
#pragma once
#include <cstdint>
#include <vector>

namespace edgebench::token {

constexpr int32_t kPad = 0;
constexpr int32_t kBos = 1;
constexpr int32_t kEos = 2;
constexpr int32_t kN = 3;      // meto L: move across the next half-edge's twin
constexpr int32_t kP = 4;      // meto R: move across the previous half-edge's twin
constexpr int32_t kB = 5;      // meto BOM: begin a sub-sequence
constexpr int32_t kCoord0 = 6; // coordinate q has id kCoord0 + q
constexpr int kDefaultBins = 512;
constexpr int kVocabularySize = kCoord0 + kDefaultBins;  // 518
// Token files and shards store ids as int16 (SPEC 8): the largest id, kCoord0 + bins - 1, must
// be at most 32767. Every entry point (prep config, CLI, Python) refuses larger bins.
constexpr int kMaxBins = 32767 - kCoord0 + 1;  // 32762

// meto's raw ids: L = 0, R = 1, BOM = 2, coordinate q -> q + 3. Model id = raw id + 3.
constexpr int32_t kMetoRawOffset = 3;

constexpr bool is_coordinate(int32_t t, int bins = kDefaultBins) { return t >= kCoord0 && t < kCoord0 + bins; }

}  // namespace edgebench::token

namespace edgebench {
using Tokens = std::vector<int32_t>;  // model ids, without BOS/EOS unless a function says so
}
