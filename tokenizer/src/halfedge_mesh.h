// Half-edge arrays over a triangle index buffer (SPEC 3). Half-edge h = 3f + j of face f has
// tip faces[h], start faces[3f + (j+1)%3], end faces[3f + (j+2)%3]; next = j+1, previous = j+2.
// Only the twins are stored: everything else is arithmetic on h.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::detail {

constexpr uint32_t kNextInFace[3] = {1, 2, 0};
constexpr uint32_t kPrevInFace[3] = {2, 0, 1};

inline uint32_t face_of(uint32_t h) { return h / 3; }
inline uint32_t next_of(uint32_t h) { return h - h % 3 + kNextInFace[h % 3]; }
inline uint32_t prev_of(uint32_t h) { return h - h % 3 + kPrevInFace[h % 3]; }

// build_twins' buffers, kept between calls.
struct TwinScratch {
  std::vector<uint32_t> start, fill;
  std::vector<uint64_t> bucket, first_seen;
};

// twin[h] = paired half-edge or -1 (border): of the half-edges on one edge, the first two seen
// (and with TwinRule::OppositeDirectionOnly only when they run the edge in opposite directions).
// O(V + F): a counting sort of the half-edges by lower vertex, then one scan of each vertex's
// bucket (halfedge_mesh.cpp).
void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 TwinScratch& scratch);

// HalfEdgeEncoder's buffers, kept between calls.
struct FaceKey {
  uint64_t key;
  uint32_t face;
};
struct TraversalScratch {
  std::vector<int32_t> twin;
  TwinScratch twin_scratch;
  std::vector<uint32_t> order, count;
  std::vector<uint64_t> packed, radix;
  std::vector<FaceKey> keyed;
  std::vector<int32_t> component;  // edge-connected component of each face (FaceOrder::MetoCentroid)
  std::vector<uint32_t> component_start;  // each component's first face in centroid order
  uint32_t components = 0;
  std::vector<uint8_t> face_visited, vertex_visited, flipped;
  std::vector<int32_t> stack;
  std::vector<int32_t> next_across, prev_across;  // the loop walks' crossings (halfedge_walk.h)
  // false: s.order has runs of equal (component, centroid) in face order, not meto's; tie_end
  // marks them (traversal.cpp order_faces).
  bool order_exact = true;
  std::vector<uint32_t> tie_end;
};

// Throws MeshError unless every coordinate is below bins, every index is in range and no
// face repeats a vertex.
void check_tokenizer_input(const QuantizedMesh& mesh);

}  // namespace edgebench::detail
