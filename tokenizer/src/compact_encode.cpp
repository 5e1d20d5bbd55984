// edgerunner-compact's encoder (SPEC-NOTES "edgerunner-compact"): the edgerunner walk (every
// face keeps its winding), each vertex it reports coded as one token when the parallelogram
// rule predicts it within 8 bins, else as its offset in the current block, else as its block
// and offset. Cost: the walk's, one pass over the vertices (each coded once), and O(1) a face
// for about 1.3 tokens a face where the walk's own tokens are 4.3.
#include "compact_code.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "halfedge_walk.h"

namespace edgebench {
namespace {

using namespace detail::compact;

// Each vertex once, before the walk: its coordinates in 10-bit lanes (x << 20 | y << 10 | z)
// in the low word, its block << 12 | offset in the high one. A step then reads one word for
// its new corner and keeps the current face's three in registers.
uint64_t coded_vertex(const uint16_t* c) {
  const Vertex v{c[0], c[1], c[2]};
  const uint64_t lanes = uint64_t(v[0]) << 20 | uint64_t(v[1]) << 10 | uint64_t(v[2]);
  return uint64_t(uint32_t(block_of(v)) << 12 | uint32_t(offset_of(v))) << 32 | lanes;
}
int32_t block_part(uint64_t coded) { return int32_t(coded >> 44); }
int32_t offset_part(uint64_t coded) { return int32_t(coded >> 32) & (kCells - 1); }

// The residual cell of w against the parallelogram prediction a + b - o, or -1, lane-parallel:
// per lane q = w + o - a - b + 8 + 256 lies in 10..518 (coordinates 0..127), so the word
// arithmetic never carries or borrows across lanes, and the residual is in [-8, 7] on every axis
// exactly when each lane's q is 256..271, i.e. its bits 4..9 read 0b010000.
int32_t residual_cell(uint64_t w, uint64_t a, uint64_t b, uint64_t o) {
  constexpr uint32_t kBias = 264u << 20 | 264u << 10 | 264u;
  constexpr uint32_t kHigh = 0x3f0u << 20 | 0x3f0u << 10 | 0x3f0u, kInRange = 0x100u << 20 | 0x100u << 10 | 0x100u;
  const uint32_t q = (uint32_t(w) + uint32_t(o) + kBias) - (uint32_t(a) + uint32_t(b));
  if ((q & kHigh) != kInRange) return -1;
  return int32_t((q >> 20 & 15) << 8 | (q >> 10 & 15) << 4 | (q & 15));
}

// The walk's faces coded as they come; the current face (the decoder's v0, v1, v2) as coded
// vertices.
class CompactSink {
 public:
  CompactSink(const QuantizedMesh& mesh, std::vector<uint64_t>& coded, Tokens& out) : out_(out) {
    coded.resize(mesh.vertex_count());
    for (size_t v = 0; v < coded.size(); ++v) coded[v] = coded_vertex(&mesh.coords[3 * v]);
    coded_ = coded.data();
    out.reserve(mesh.face_count() * 3 / 2 + 16);
  }
  void begin(uint32_t a, uint32_t b, uint32_t c) {
    v0_ = coded_[a], v1_ = coded_[b], v2_ = coded_[c];
    block_ = block_part(v0_);
    out_.push_back(kStart + block_);
    out_.push_back(kOffset + offset_part(v0_));
    for (const uint64_t p : {v1_, v2_}) {
      if (block_part(p) != block_) out_.push_back(kBlock + block_part(p)), block_ = block_part(p);
      out_.push_back(kOffset + offset_part(p));
    }
  }
  void step(bool n, uint32_t index) {
    const int control = n ? 0 : 1;
    const uint64_t w = coded_[index];
    // The gate's ends (v0 and v2 for N, v1 and v0 for P) minus the corner opposite them.
    const int32_t cell = residual_cell(w, v0_, n ? v2_ : v1_, n ? v1_ : v2_);
    const int32_t block = block_part(w), offset = offset_part(w);
    // The first token chosen without a branch (which of the three a step takes is data, and
    // mispredicted often); only a new block writes a second.
    const int32_t first = cell >= 0 ? kResidual + control * kCells + cell
                          : block == block_ ? kStepOffset + control * kCells + offset
                                            : kStepBlock + control * kBlocks + block;
    out_.push_back(first);
    if (cell < 0 && block != block_) out_.push_back(kOffset + offset);
    block_ = block;
    (n ? v1_ : v2_) = v0_;
    v0_ = w;
  }

 private:
  const uint64_t* coded_ = nullptr;
  Tokens& out_;
  uint64_t v0_ = 0, v1_ = 0, v2_ = 0;
  int32_t block_ = -1;  // the current block: the last vertex's
};

}  // namespace

CompactEncoder::CompactEncoder() : walk_(TraversalPolicy::edgerunner()) {}

size_t CompactEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  if (mesh.bins != kBins)
    throw MeshError("edgerunner-compact encodes meshes quantized to " + std::to_string(kBins) + " bins, got " + std::to_string(mesh.bins));
  out.clear();
  CompactSink sink(mesh, coded_, out);
  return walk_.walk(mesh, sink);
}

}  // namespace edgebench
