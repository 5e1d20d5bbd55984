// edgerunner-compact's encoder (SPEC-NOTES "edgerunner-compact"): the edgerunner walk (every
// face keeps its winding), then each vertex it writes re-coded: one token when the
// parallelogram rule predicts it within 8 bins, else its offset in the current block, else its
// block and offset. Cost: the walk's, plus one pass over its tokens.
#include "compact_code.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench {

using namespace detail::compact;

CompactEncoder::CompactEncoder() : walk_(TraversalPolicy::edgerunner()) {}

size_t CompactEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  if (mesh.bins != kBins)
    throw MeshError("edgerunner-compact encodes meshes quantized to " + std::to_string(kBins) + " bins, got " + std::to_string(mesh.bins));
  const size_t subsequences = walk_.encode(mesh, walk_tokens_);
  out.clear();
  out.reserve(walk_tokens_.size() / 3 + 16);
  const int32_t* t = walk_tokens_.data();
  const size_t n = walk_tokens_.size();
  Face face;
  int32_t block = -1;  // the current block: the last vertex's
  auto vertex_from = [](const int32_t* c) { return Vertex{c[0] - token::kCoord0, c[1] - token::kCoord0, c[2] - token::kCoord0}; };
  for (size_t i = 0; i < n;) {
    if (t[i] == token::kB) {
      const Vertex v[3] = {vertex_from(t + i + 1), vertex_from(t + i + 4), vertex_from(t + i + 7)};
      out.push_back(kStart + block_of(v[0]));
      out.push_back(kOffset + offset_of(v[0]));
      block = block_of(v[0]);
      for (int k = 1; k < 3; ++k) {
        if (block_of(v[k]) != block) out.push_back(kBlock + block_of(v[k])), block = block_of(v[k]);
        out.push_back(kOffset + offset_of(v[k]));
      }
      face = {v[0], v[1], v[2]};
      i += 10;
      continue;
    }
    const int control = t[i] == token::kN ? 0 : 1;
    const Vertex w = vertex_from(t + i + 1);
    const int32_t cell = residual_of(w, face.predicted(control));
    if (cell >= 0) {
      out.push_back(kResidual + control * kCells + cell);
    } else if (block_of(w) == block) {
      out.push_back(kStepOffset + control * kCells + offset_of(w));
    } else {
      out.push_back(kStepBlock + control * kBlocks + block_of(w));
      out.push_back(kOffset + offset_of(w));
    }
    block = block_of(w);
    face.advance(control, w);
    i += 4;
  }
  return subsequences;
}

}  // namespace edgebench
