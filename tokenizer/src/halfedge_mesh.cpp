#include "halfedge_mesh.h"

#include <algorithm>
#include <string>

namespace edgebench::detail {

// The half-edges bucketed by their lower vertex (a counting sort, so each bucket holds its
// half-edges by h), then each bucket scanned once: the first half-edge to each higher vertex
// waits in first_seen[higher] = (lower + 1) << 32 | h, the second meets it (the edge's first
// two by first sight), later ones find the slot closed. No bucket is sorted.
void build_twins(std::span<const uint32_t> faces, size_t vertex_count, TwinRule rule, std::vector<int32_t>& twin,
                 TwinScratch& scratch) {
  const uint32_t n = uint32_t(faces.size() - faces.size() % 3);
  std::vector<uint32_t>& start = scratch.start;
  std::vector<uint64_t>& bucket = scratch.bucket;  // higher << 32 | h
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
    std::vector<uint32_t>& fill = scratch.fill;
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
  constexpr uint32_t kClosed = 0xffffffffu;  // the edge's first two are seen (h < 2^32 - 1)
  std::vector<uint64_t>& first_seen = scratch.first_seen;
  first_seen.assign(vertex_count, 0);
  uint64_t* seen = first_seen.data();
  int32_t* tw = twin.data();
  for (size_t v = 0; v < vertex_count; ++v) {
    const uint64_t stamp = uint64_t(v + 1) << 32;
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const uint32_t higher = uint32_t(bucket[i] >> 32), h = uint32_t(bucket[i]);
      uint64_t& slot = seen[higher];
      if ((slot & ~uint64_t(kClosed)) != stamp) {  // first of its edge in this bucket
        slot = stamp | h;
        continue;
      }
      const uint32_t a = uint32_t(slot);
      if (a == kClosed) continue;
      slot = stamp | kClosed;
      // a seen first; twins unless the rule wants opposite directions
      if (rule == TwinRule::FirstTwoAnyWinding || faces[next_of(a)] == faces[prev_of(h)]) tw[a] = int32_t(h), tw[h] = int32_t(a);
    }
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
