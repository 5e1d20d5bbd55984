// BPT's and DeepMesh's encoder (SPEC-NOTES "BPT and DeepMesh"): the faces around a centre vertex
// become one patch (the centre, then the walk around it), and each vertex a block/offset code
// with its repeated leading levels left out. One walk and one coder serve both: they differ
// only in their bins and how many levels the code has.
#include <algorithm>
#include <array>
#include <tuple>

#include "edgebench/tokenizer/tokenizer.h"
#include "halfedge_mesh.h"
#include "patch_code.h"

namespace edgebench {
namespace {

constexpr PatchCode kBpt{"bpt", 128, 2, {8, 16, 1}};
constexpr PatchCode kDeepMesh{"deepmesh", 512, 3, {4, 8, 16}};

}  // namespace

const PatchCode& bpt_code() { return kBpt; }
const PatchCode& deepmesh_code() { return kDeepMesh; }
int32_t patch_start_base(const PatchCode& code) { return detail::level_base(code, code.levels); }
int32_t patch_code_vocabulary(const PatchCode& code) { return patch_start_base(code) + code.sizes[0] * code.sizes[0] * code.sizes[0]; }

// serializaiton.patchified_mesh, in O(F log F) where the public code is quadratic. Repeatedly:
// the first unvisited face (in face order); of its corners the first with the highest current
// degree is the centre; its unvisited faces, each as (u < v, face), sorted; the walk starts at
// the lowest vertex that ends a fan (one face), else at the first face's u, and each step takes
// the first unused face (in that order) holding the current vertex, until none does. The walk
// is reversed when the last face (in face order) on {centre, w0, w1} does not run centre, w0,
// w1 (the dictionary the public code fills keeps the last face's entry). Degrees: the centre's
// becomes its faces left over, the walk's ends lose 1, its inner vertices 2. Appends the centre,
// the walk and kPatchEnd per patch to `out`; returns the number of patches.
size_t patch_walk(const QuantizedMesh& m, std::vector<uint32_t>& out) {
  detail::check_tokenizer_input(m);
  out.clear();
  const size_t V = m.vertex_count(), F = m.face_count();
  const uint32_t* tri = m.faces.data();
  std::vector<uint32_t> start(V + 1, 0), incident(3 * F);
  for (size_t i = 0; i < 3 * F; ++i) ++start[tri[i] + 1];
  for (size_t v = 0; v < V; ++v) start[v + 1] += start[v];
  std::vector<int64_t> degree(V);
  for (size_t v = 0; v < V; ++v) degree[v] = start[v + 1] - start[v];
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t i = 0; i < 3 * F; ++i) incident[fill[tri[i]]++] = i / 3;  // by face, ascending
  }
  std::vector<uint8_t> visited(F, 0);
  struct Fan {
    uint32_t u, v, face;
    bool operator<(const Fan& o) const { return std::tie(u, v, face) < std::tie(o.u, o.v, o.face); }
  };
  std::vector<Fan> fan;
  std::vector<std::pair<uint32_t, uint32_t>> holders;  // (vertex, position in fan)
  std::vector<uint8_t> used;
  std::vector<uint32_t> walk;
  size_t patches = 0;
  for (uint32_t cursor = 0;; ++patches) {
    while (cursor < F && visited[cursor]) ++cursor;
    if (cursor == F) break;
    const uint32_t* first = tri + 3 * size_t(cursor);
    uint32_t centre = first[0];
    for (int k = 1; k < 3; ++k)
      if (degree[first[k]] > degree[centre]) centre = first[k];
    fan.clear();
    for (uint32_t i = start[centre]; i < start[centre + 1]; ++i) {
      const uint32_t f = incident[i];
      if (visited[f]) continue;
      uint32_t others[2], k = 0;
      for (int c = 0; c < 3; ++c)
        if (tri[3 * size_t(f) + c] != centre) others[k++] = tri[3 * size_t(f) + c];
      fan.push_back({std::min(others[0], others[1]), std::max(others[0], others[1]), f});
    }
    std::sort(fan.begin(), fan.end());
    holders.clear();
    for (uint32_t i = 0; i < fan.size(); ++i) holders.push_back({fan[i].u, i}), holders.push_back({fan[i].v, i});
    std::sort(holders.begin(), holders.end());
    uint32_t first_vertex = fan[0].u;
    bool found_end = false;
    for (size_t i = 0; i < holders.size();) {  // vertices on one face only: the fan's ends
      size_t j = i;
      while (j < holders.size() && holders[j].first == holders[i].first) ++j;
      if (j - i == 1 && !found_end) first_vertex = holders[i].first, found_end = true;  // the lowest such
      i = j;
    }
    used.assign(fan.size(), 0);
    walk.assign(1, first_vertex);
    while (walk.size() <= fan.size()) {
      const uint32_t at = walk.back();
      auto it = std::lower_bound(holders.begin(), holders.end(), std::make_pair(at, 0u));
      while (it != holders.end() && it->first == at && used[it->second]) ++it;
      if (it == holders.end() || it->first != at) break;
      used[it->second] = 1;
      const Fan& step = fan[it->second];
      walk.push_back(step.u == at ? step.v : step.u);
    }
    if (walk.size() >= 2) {
      // The last face on {centre, walk[0], walk[1]} decides.
      uint32_t last = 0;
      bool any = false;
      for (uint32_t i = start[centre]; i < start[centre + 1]; ++i) {
        const uint32_t* t = tri + 3 * size_t(incident[i]);
        const bool has0 = t[0] == walk[0] || t[1] == walk[0] || t[2] == walk[0];
        const bool has1 = t[0] == walk[1] || t[1] == walk[1] || t[2] == walk[1];
        if (has0 && has1) last = incident[i], any = true;
      }
      const uint32_t* t = tri + 3 * size_t(last);
      int c = 0;
      while (t[c] != centre) ++c;
      if (any && !(t[(c + 1) % 3] == walk[0] && t[(c + 2) % 3] == walk[1])) std::reverse(walk.begin(), walk.end());
    }
    degree[centre] = int64_t(fan.size()) - int64_t(walk.size()) + 1;
    for (size_t i = 0; i < walk.size(); ++i) degree[walk[i]] -= (i == 0 || i + 1 == walk.size()) ? 1 : 2;
    for (uint32_t i = 0; i < fan.size(); ++i)
      if (used[i]) visited[fan[i].face] = 1;
    out.push_back(centre);
    out.insert(out.end(), walk.begin(), walk.end());
    out.push_back(kPatchEnd);
  }
  return patches;
}

// get_block_representation with use_special_block and block_compressed: each vertex writes its
// level ids from the first that differs from the previous vertex's (at least the last level);
// a patch's centre writes all of them, its first level shifted to the patch-start range, and
// the vertex after it all of them again (the public code compares with the shifted id, which
// never matches). The first patch's centre writes its ids unshifted. Model id = code + 6.
size_t patch_encode(const PatchCode& code, const QuantizedMesh& m, Tokens& out) {
  if (m.bins != code.bins)
    throw MeshError(std::string(code.name) + " encodes meshes quantized to " + std::to_string(code.bins) + " bins, got " +
                    std::to_string(m.bins));
  std::vector<uint32_t> rows;
  const size_t patches = patch_walk(m, rows);
  out.clear();
  std::array<int32_t, 3> current{-1, -1, -1};
  bool patch_start = false;
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r] == kPatchEnd) {
      patch_start = true;
      continue;
    }
    const std::array<int32_t, 3> ids = detail::level_codes(code, &m.coords[3 * size_t(rows[r])]);
    int from = 0;
    if (patch_start) {
      out.push_back(token::kCoord0 + ids[0] + patch_start_base(code));
      for (int l = 1; l < code.levels; ++l) out.push_back(token::kCoord0 + ids[l]);
      current = ids;
      current[0] = -1;  // the shifted id: the next vertex writes every level
      patch_start = false;
      continue;
    }
    while (from < code.levels - 1 && ids[from] == current[from]) ++from;
    for (int l = from; l < code.levels; ++l) out.push_back(token::kCoord0 + ids[l]);
    current = ids;
  }
  return patches;
}

}  // namespace edgebench
