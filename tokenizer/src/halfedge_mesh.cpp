#include "halfedge_mesh.h"

#include <algorithm>
#include <string>

namespace edgebench::detail {

// The half-edges bucketed by their lower vertex (a counting sort), each bucket sorted by
// (higher vertex, h): an edge's half-edges are then adjacent, by first sight, and its first two
// are the first two of their run. A bucket holds one vertex's edges to higher vertices, a few.
void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 EdgeGroups& edges) {
  const uint32_t n = uint32_t(faces.size() - faces.size() % 3);
  std::vector<uint32_t>& start = edges.scratch;
  std::vector<uint64_t>& bucket = edges.edge;  // higher << 32 | h
  start.assign(vertex_count + 1, 0);
  // Face by face: half-edge 3f runs b -> c, 3f + 1 c -> a, 3f + 2 a -> b (SPEC 3).
  const uint32_t* t = faces.data();
  for (uint32_t h = 0; h < n; h += 3) {
    const uint32_t a = t[h], b = t[h + 1], c = t[h + 2];
    ++start[std::min(b, c) + 1], ++start[std::min(c, a) + 1], ++start[std::min(a, b) + 1];
  }
  for (size_t v = 1; v <= vertex_count; ++v) start[v] += start[v - 1];
  bucket.resize(n);
  {
    std::vector<uint32_t>& fill = edges.halfedges;
    fill.assign(start.begin(), start.end() - 1);
    uint32_t* at = fill.data();
    uint64_t* out = bucket.data();
    for (uint32_t h = 0; h < n; h += 3) {
      const uint32_t a = t[h], b = t[h + 1], c = t[h + 2];
      out[at[std::min(b, c)]++] = uint64_t(std::max(b, c)) << 32 | h;
      out[at[std::min(c, a)]++] = uint64_t(std::max(c, a)) << 32 | (h + 1);
      out[at[std::min(a, b)]++] = uint64_t(std::max(a, b)) << 32 | (h + 2);
    }
  }
  twin.assign(n, -1);
  auto pair = [&](uint32_t a, uint32_t b) {  // a seen first; twins unless the rule wants opposite directions
    if (rule == TwinRule::FirstTwoAnyWinding || faces[next_of(a)] == faces[prev_of(b)]) twin[a] = int32_t(b), twin[b] = int32_t(a);
  };
  for (size_t v = 0; v < vertex_count; ++v) {
    uint64_t* first = bucket.data() + start[v];
    uint64_t* last = bucket.data() + start[v + 1];
    if (last - first < 2) continue;
    // By (higher, h): one edge's half-edges adjacent, by first sight. Insertion sort: a bucket
    // holds a few (std::sort above 16).
    if (last - first > 16) {
      std::sort(first, last);
    } else {
      for (uint64_t* i = first + 1; i < last; ++i) {
        const uint64_t x = *i;
        uint64_t* j = i;
        for (; j > first && x < *(j - 1); --j) *j = *(j - 1);
        *j = x;
      }
    }
    for (uint64_t* i = first; i + 1 < last; ++i)
      if (*i >> 32 == *(i + 1) >> 32 && (i == first || *(i - 1) >> 32 != *i >> 32)) pair(uint32_t(*i), uint32_t(*(i + 1)));
  }
}

// One branch-free pass over each array (what every encode pays); only a bad mesh is searched
// again for the first problem to name.
void check_tokenizer_input(const QuantizedMesh& mesh) {
  const size_t v = mesh.vertex_count();
  uint16_t largest = 0;
  for (uint16_t c : mesh.coords) largest = std::max(largest, c);
  if (!mesh.coords.empty() && int(largest) >= mesh.bins)
    for (uint16_t c : mesh.coords)
      if (int(c) >= mesh.bins)
        throw MeshError("coordinate " + std::to_string(c) + " outside 0.." + std::to_string(mesh.bins - 1));
  if (mesh.faces.size() % 3) throw MeshError("face array size is not a multiple of 3");
  const uint32_t* t = mesh.faces.data();
  bool bad = false;
  for (size_t i = 0; i < mesh.faces.size(); i += 3)
    bad |= (t[i] >= v) | (t[i + 1] >= v) | (t[i + 2] >= v) | (t[i] == t[i + 1]) | (t[i + 1] == t[i + 2]) | (t[i] == t[i + 2]);
  if (!bad) return;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* c = &mesh.faces[3 * f];
    if (c[0] >= v || c[1] >= v || c[2] >= v)
      throw MeshError("face " + std::to_string(f) + " indexes a vertex out of range");
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
      throw MeshError("face " + std::to_string(f) + " repeats a vertex (clean the mesh first)");
  }
}

}  // namespace edgebench::detail
