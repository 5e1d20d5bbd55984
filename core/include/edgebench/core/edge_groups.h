// Half-edges grouped by undirected edge: the adjacency behind topology (mesh_quality), AMT's
// strips and edgerunner-opt's (the walk's twins need only an edge's first two: halfedge_mesh.cpp).
//
// Half-edge h = 3f + j of face f lies opposite corner j: it runs from faces[3f + (j+1)%3] to
// faces[3f + (j+2)%3] (SPEC 3), so faces[h] is the corner it does not touch.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace edgebench {

struct EdgeGroups {
  // Every half-edge, sorted by (lower vertex, higher vertex) of its edge, the half-edges of one
  // edge in order of first sight (h ascending): one edge's half-edges are adjacent.
  std::vector<uint32_t> halfedges;
  // edge[i] = lower << 32 | higher vertex of halfedges[i]'s edge: equal values, same edge (a
  // half-edge between a vertex and itself, of a face that repeats a vertex, has lower == higher).
  std::vector<uint64_t> edge;
  std::vector<uint32_t> scratch;  // kept between calls, as the two arrays above
};

// Fills `groups` for a triangle index buffer whose indices are below vertex_count.
// Cost: O(V + F): a counting sort by lower vertex, then a sort of each vertex's short bucket by
// (higher vertex, h) (insertion sort; std::sort above 16 entries). Reuses the buffers' capacity.
void edge_groups(std::span<const uint32_t> faces, size_t vertex_count, EdgeGroups& groups);

inline uint32_t edge_lower(uint64_t edge) { return uint32_t(edge >> 32); }
inline uint32_t edge_higher(uint64_t edge) { return uint32_t(edge); }

// Calls visit(first, count) for each edge: halfedges[first .. first + count) are its half-edges.
template <class Visit>
void for_each_edge_group(const EdgeGroups& groups, Visit visit) {
  const size_t n = groups.edge.size();
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && groups.edge[j] == groups.edge[i]) ++j;
    visit(i, j - i);
    i = j;
  }
}

}  // namespace edgebench
