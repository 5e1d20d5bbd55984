// Half-edge arrays over a triangle index buffer (SPEC 3). Half-edge h = 3f + j of face f has
// tip faces[h], start faces[3f + (j+1)%3], end faces[3f + (j+2)%3]; next = j+1, previous = j+2.
// Only the twins are stored: everything else is arithmetic on h.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "edgebench/core/edge_groups.h"
#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::detail {

constexpr uint32_t kNextInFace[3] = {1, 2, 0};
constexpr uint32_t kPrevInFace[3] = {2, 0, 1};

inline uint32_t face_of(uint32_t h) { return h / 3; }
inline uint32_t next_of(uint32_t h) { return h - h % 3 + kNextInFace[h % 3]; }
inline uint32_t prev_of(uint32_t h) { return h - h % 3 + kPrevInFace[h % 3]; }

// twin[h] = paired half-edge or -1 (border): of the half-edges on one edge, the first two seen
// (and with TwinRule::OppositeDirectionOnly only when they run the edge in opposite directions).
// Linear time: a counting sort of the half-edges by lower vertex, then a scan of each vertex's
// few (halfedge_mesh.cpp). `edges` is scratch space (its arrays do not hold edge groups after).
void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 EdgeGroups& edges);

// HalfEdgeEncoder's buffers, kept between calls.
struct FaceKey {
  uint64_t key;
  uint32_t face;
};
struct TraversalScratch {
  std::vector<int32_t> twin;
  EdgeGroups edges;
  std::vector<uint32_t> order, count;
  std::vector<uint64_t> packed, radix;
  std::vector<FaceKey> keyed;
  std::vector<int32_t> component;  // edge-connected component of each face (FaceOrder::MetoCentroid)
  uint32_t components = 0;
  std::vector<uint8_t> face_visited, vertex_visited, flipped;
  std::vector<int32_t> stack;
};

// Throws MeshError unless every coordinate is below bins, every index is in range and no
// face repeats a vertex.
void check_tokenizer_input(const QuantizedMesh& mesh);

}  // namespace edgebench::detail
