// edgerunner-compact's vocabulary (SPEC-NOTES "edgerunner-compact"), shared by its encoder and
// its grammar: 128 bins; a vertex is written as one step token when the parallelogram rule
// predicts it within [-8, 7] bins on every axis, else as its offset in the current block (the
// last vertex's block of 16^3 bins), else as its block and then its offset. The step's control
// (N or P, as EdgeRunner) is fused into its first token.
#pragma once
#include <array>
#include <cstdint>

#include "edgebench/tokenizer/vocabulary.h"

namespace edgebench::detail::compact {

constexpr int kBins = 128;
constexpr int kSide = 16;                      // bins per block side
constexpr int32_t kBlocks = (kBins / kSide) * (kBins / kSide) * (kBins / kSide);  // 512
constexpr int32_t kCells = kSide * kSide * kSide;                                 // 4,096 offsets or residuals
constexpr int kResidualMin = -kSide / 2;       // residuals -8..7 per axis

// Model ids, range by range.
constexpr int32_t kStart = token::kCoord0;     // S b: a sub-sequence's first vertex, block b
constexpr int32_t kBlock = kStart + kBlocks;   // a first-face vertex in a new block
constexpr int32_t kOffset = kBlock + kBlocks;  // an offset in the current (or just given) block
constexpr int32_t kResidual = kOffset + kCells;          // + c * kCells: step c (0 N, 1 P), residual
constexpr int32_t kStepOffset = kResidual + 2 * kCells;  // + c * kCells: step c, offset in the current block
constexpr int32_t kStepBlock = kStepOffset + 2 * kCells; // + c * kBlocks: step c, new block (its offset follows)
constexpr int32_t kVocabularySize = kStepBlock + 2 * kBlocks;  // 22,534

using Vertex = std::array<int32_t, 3>;

// Coordinates are 0..127 wherever these are called on them (the grammar checks a residual's
// result first), so shifts and masks stand for the divisions.
inline int32_t block_of(const Vertex& v) { return (v[0] >> 4) << 6 | (v[1] >> 4) << 3 | v[2] >> 4; }
inline int32_t offset_of(const Vertex& v) { return (v[0] & 15) << 8 | (v[1] & 15) << 4 | (v[2] & 15); }
inline Vertex vertex_at(int32_t block, int32_t offset) {
  return {(block >> 6) << 4 | offset >> 8, ((block >> 3) & 7) << 4 | ((offset >> 4) & 15), (block & 7) << 4 | (offset & 15)};
}
// The residual cell of w - predicted, or -1 when an axis falls outside [-8, 7].
inline int32_t residual_of(const Vertex& w, const Vertex& predicted) {
  const uint32_t r0 = uint32_t(w[0] - predicted[0] - kResidualMin), r1 = uint32_t(w[1] - predicted[1] - kResidualMin),
                 r2 = uint32_t(w[2] - predicted[2] - kResidualMin);
  if ((r0 | r1 | r2) >= uint32_t(kSide)) return -1;
  return int32_t(r0 << 8 | r1 << 4 | r2);
}
inline Vertex apply_residual(const Vertex& predicted, int32_t cell) {
  return {predicted[0] + (cell >> 8) + kResidualMin, predicted[1] + ((cell >> 4) & 15) + kResidualMin,
          predicted[2] + (cell & 15) + kResidualMin};
}
static_assert(kBins == 128 && kSide == 16, "the shifts above assume 8 blocks of 16 bins per axis");

// The decoder's current face as EdgeRunner's decoder keeps it (SPEC 3): v0 the newest corner.
// Step N builds (w, v0, v2) across edge v0 v2, P builds (w, v1, v0) across v1 v0; the
// parallelogram rule predicts w as the gate's ends minus the corner opposite them.
struct Face {
  Vertex v0{}, v1{}, v2{};
  Vertex predicted(int control) const {
    const Vertex &a = v0, &b = control == 0 ? v2 : v1, &opposite = control == 0 ? v1 : v2;
    return {a[0] + b[0] - opposite[0], a[1] + b[1] - opposite[1], a[2] + b[2] - opposite[2]};
  }
  bool on_gate(int control, const Vertex& w) const { return w == v0 || w == (control == 0 ? v2 : v1); }
  void advance(int control, const Vertex& w) {
    if (control == 0) v1 = v0;
    else v2 = v0;
    v0 = w;
  }
};

}  // namespace edgebench::detail::compact
