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

// Stable counting sort of `in` by key(x) in [0, key_count): O(n + key_count).
template <typename Key>
void counting_sort(const std::vector<uint32_t>& in, std::vector<uint32_t>& out, std::vector<uint32_t>& count,
                   size_t key_count, Key key) {
  count.assign(key_count + 1, 0);
  for (uint32_t x : in) ++count[key(x) + 1];
  for (size_t k = 1; k <= key_count; ++k) count[k] += count[k - 1];
  out.resize(in.size());
  for (uint32_t x : in) out[count[key(x)]++] = x;
}

// order = the half-edges sorted by (min vertex, max vertex) of their edge, ties in order of first
// sight (h ascending): each undirected edge's half-edges end up next to each other, and
// keys[i] = min << 32 | max of order[i]'s edge (equal keys: same edge). count is scratch.
// O(V + F) (plus O(d log d) at a vertex with d > 16 edges to higher vertices).
void sort_halfedges_by_edge(std::span<const uint32_t> faces, size_t vertex_count, std::vector<uint32_t>& order,
                            std::vector<uint64_t>& keys, std::vector<uint32_t>& count);

// twin[h] = paired half-edge or -1 (border). Linear time: sort_halfedges_by_edge, then one
// scan. The buffers are scratch space.
void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule,
                 std::vector<int32_t>& twin, std::vector<uint32_t>& order, std::vector<uint64_t>& keys,
                 std::vector<uint32_t>& count);

// HalfEdgeEncoder's buffers, kept between calls.
struct FaceKey {
  uint64_t key;
  uint32_t face;
};
struct TraversalScratch {
  std::vector<int32_t> twin;
  std::vector<uint32_t> order, count;
  std::vector<uint64_t> keys, packed, radix;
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
