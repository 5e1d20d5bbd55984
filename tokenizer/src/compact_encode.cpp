// edgerunner-compact's encoder (SPEC-NOTES "edgerunner-compact"): the edgerunner walk (every
// face keeps its winding), each vertex it reports coded as one token when the parallelogram
// rule predicts it within 8 bins, else as its offset in the current block, else as its block
// and offset. Cost: the walk's; the coding is O(1) a face and writes about 1.3 tokens a face
// where the walk's own tokens are 4.3.
#include "compact_code.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "halfedge_walk.h"

namespace edgebench {
namespace {

using namespace detail::compact;

// The walk's faces coded as they come. The current face is kept as vertex indices (the
// decoder's v0, v1, v2), so a step moves indices, not coordinates.
class CompactSink {
 public:
  CompactSink(const QuantizedMesh& mesh, Tokens& out) : coords_(mesh.coords.data()), out_(out) {
    out.reserve(mesh.face_count() * 3 / 2 + 16);
  }
  void begin(uint32_t a, uint32_t b, uint32_t c) {
    const uint32_t v[3] = {a, b, c};
    block_ = block_of(vertex(a));
    out_.push_back(kStart + block_);
    out_.push_back(kOffset + offset_of(vertex(a)));
    for (int k = 1; k < 3; ++k) {
      const Vertex p = vertex(v[k]);
      const int32_t block = block_of(p);
      if (block != block_) out_.push_back(kBlock + block), block_ = block;
      out_.push_back(kOffset + offset_of(p));
    }
    v0_ = a, v1_ = b, v2_ = c;
  }
  void step(bool n, uint32_t index) {
    const int control = n ? 0 : 1;
    const Vertex w = vertex(index);
    // Face::predicted on indices: the gate's ends (v0 and v2 for N, v1 and v0 for P) minus the
    // corner opposite them.
    const uint16_t *a = coords_ + 3 * size_t(v0_), *b = coords_ + 3 * size_t(n ? v2_ : v1_), *o = coords_ + 3 * size_t(n ? v1_ : v2_);
    const Vertex predicted{a[0] + b[0] - o[0], a[1] + b[1] - o[1], a[2] + b[2] - o[2]};
    const int32_t cell = residual_of(w, predicted);
    const int32_t block = block_of(w);
    if (cell >= 0) {
      out_.push_back(kResidual + control * kCells + cell);
    } else if (block == block_) {
      out_.push_back(kStepOffset + control * kCells + offset_of(w));
    } else {
      out_.push_back(kStepBlock + control * kBlocks + block);
      out_.push_back(kOffset + offset_of(w));
    }
    block_ = block;
    (n ? v1_ : v2_) = v0_;
    v0_ = index;
  }

 private:
  Vertex vertex(uint32_t v) const {
    const uint16_t* c = coords_ + 3 * size_t(v);
    return {c[0], c[1], c[2]};
  }
  const uint16_t* coords_;
  Tokens& out_;
  uint32_t v0_ = 0, v1_ = 0, v2_ = 0;
  int32_t block_ = -1;  // the current block: the last vertex's
};

}  // namespace

CompactEncoder::CompactEncoder() : walk_(TraversalPolicy::edgerunner()) {}

size_t CompactEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  if (mesh.bins != kBins)
    throw MeshError("edgerunner-compact encodes meshes quantized to " + std::to_string(kBins) + " bins, got " + std::to_string(mesh.bins));
  out.clear();
  CompactSink sink(mesh, out);
  return walk_.walk(mesh, sink);
}

}  // namespace edgebench
