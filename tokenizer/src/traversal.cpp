// The half-edge traversal behind the edgerunner and meto tokenizers (SPEC 3): one engine, the
// policy decides twins, flips and the S-case branch order.
#include <algorithm>
#include <limits>

#include "halfedge_mesh.h"

namespace edgebench {
namespace {
using namespace detail;

// Half-edge view honouring per-face flips (only the meto policy ever flips a face).
struct HalfEdges {
  const uint32_t* tri;
  const int32_t* twin;
  const uint8_t* flipped;

  uint32_t tip(uint32_t h) const { return tri[h]; }
  uint32_t start(uint32_t h) const { return tri[flipped[face_of(h)] ? prev_of(h) : next_of(h)]; }
  uint32_t end(uint32_t h) const { return tri[flipped[face_of(h)] ? next_of(h) : prev_of(h)]; }
  uint32_t next(uint32_t h) const { return flipped[face_of(h)] ? prev_of(h) : next_of(h); }
  uint32_t prev(uint32_t h) const { return flipped[face_of(h)] ? next_of(h) : prev_of(h); }
};

// Face centroid key in meto's order (y, then z, then x), on coordinate sums: the sums order
// exactly as meto's float centroids do, since every sum is an integer below 2^18.
uint64_t centroid_key(const QuantizedMesh& m, uint32_t f) {
  uint64_t sum[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) sum[a] += m.coords[3 * size_t(m.faces[3 * f + k]) + a];
  return sum[1] << 36 | sum[2] << 18 | sum[0];
}

// meto's half-edge order inside a face: border first, then by tip-to-twin-tip distance, with
// the comparator exactly as the release writes it (it says "less" for two borders both ways),
// run through libstdc++'s insertion sort for three elements. Only the first one is ever used.
uint32_t first_halfedge(const QuantizedMesh& m, const int32_t* twin, uint32_t f) {
  auto dist2 = [&](uint32_t h) {
    const uint16_t* a = &m.coords[3 * size_t(m.faces[h])];
    const uint16_t* b = &m.coords[3 * size_t(m.faces[uint32_t(twin[h])])];
    int64_t d = 0;
    for (int k = 0; k < 3; ++k) d += (int64_t(b[k]) - a[k]) * (int64_t(b[k]) - a[k]);
    return d;
  };
  auto less = [&](uint32_t x, uint32_t y) {
    if (twin[x] < 0) return true;
    if (twin[y] < 0) return false;
    return dist2(x) < dist2(y);
  };
  uint32_t h[3] = {3 * f, 3 * f + 1, 3 * f + 2};
  for (int i = 1; i < 3; ++i) {
    const uint32_t v = h[i];
    int j = i;
    if (less(v, h[0])) {
      for (; j > 0; --j) h[j] = h[j - 1];
    } else {
      for (; less(v, h[j - 1]); --j) h[j] = h[j - 1];
    }
    h[j] = v;
  }
  return h[0];
}

}  // namespace

size_t HalfEdgeEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  detail::check_tokenizer_input(mesh);
  out.clear();
  const uint32_t F = uint32_t(mesh.face_count());
  const size_t V = mesh.vertex_count();
  if (F == 0) return 0;
  Scratch& s = s_;
  build_twins(mesh.faces, V, policy_.twins, s.twin, s.order, s.tmp, s.count);
  const int32_t* twin = s.twin.data();

  // Face order: by centroid, then components labelled in that order, then by (component, centroid).
  s.key.resize(F);
  for (uint32_t f = 0; f < F; ++f) s.key[f] = centroid_key(mesh, f);
  s.order.resize(F);
  for (uint32_t f = 0; f < F; ++f) s.order[f] = f;
  const uint64_t* key = s.key.data();
  std::sort(s.order.begin(), s.order.end(), [key](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  s.component.assign(F, -1);
  int32_t components = 0;
  for (uint32_t f : s.order) {
    if (s.component[f] >= 0) continue;
    s.stack.assign(1, int32_t(f));
    s.component[f] = components;
    while (!s.stack.empty()) {
      const uint32_t g = uint32_t(s.stack.back());
      s.stack.pop_back();
      for (uint32_t h = 3 * g; h < 3 * g + 3; ++h) {
        if (twin[h] < 0 || s.component[face_of(uint32_t(twin[h]))] >= 0) continue;
        s.component[face_of(uint32_t(twin[h]))] = components;
        s.stack.push_back(int32_t(face_of(uint32_t(twin[h]))));
      }
    }
    ++components;
  }
  const int32_t* comp = s.component.data();
  std::sort(s.order.begin(), s.order.end(), [key, comp](uint32_t a, uint32_t b) {
    return comp[a] != comp[b] ? comp[a] < comp[b] : key[a] < key[b];
  });

  s.flipped.assign(F, 0);
  s.face_visited.assign(F, 0);
  s.vertex_visited.assign(V, 0);
  uint8_t* face_done = s.face_visited.data();
  uint8_t* vertex_done = s.vertex_visited.data();
  const HalfEdges he{mesh.faces.data(), twin, s.flipped.data()};
  for (uint32_t h = 0; h < 3 * F; ++h)
    if (twin[h] < 0) vertex_done[he.start(h)] = vertex_done[he.end(h)] = 1;

  const uint16_t* coords = mesh.coords.data();
  out.reserve(size_t(F) * 5 + 16);
  auto emit_vertex = [&](uint32_t v) {
    const uint16_t* c = coords + 3 * size_t(v);
    out.insert(out.end(), {token::kCoord0 + c[0], token::kCoord0 + c[1], token::kCoord0 + c[2]});
  };
  size_t subsequences = 0;
  auto begin_subsequence = [&](uint32_t c) {
    out.push_back(token::kB);
    emit_vertex(he.tip(c));
    emit_vertex(he.start(c));
    emit_vertex(he.end(c));
    vertex_done[he.start(c)] = vertex_done[he.end(c)] = 1;
    ++subsequences;
  };
  auto done = [&](int32_t h) { return h < 0 || face_done[face_of(uint32_t(h))]; };

  // Border-loop length as meto measures it. meto can loop forever on some inconsistently
  // oriented regions; past a bound that no terminating walk reaches we call the loop unbounded.
  const size_t step_limit = 6 * size_t(F) + 16;
  auto loop_length = [&](uint32_t start, bool forward) -> size_t {
    auto step = [&](uint32_t h) { return forward ? he.next(h) : he.prev(h); };
    size_t length = 0, steps = 0;
    uint32_t cur = start;
    do {
      ++length;
      cur = step(cur);
      while (!done(twin[cur])) {
        cur = step(uint32_t(twin[cur]));
        if (++steps > step_limit) return std::numeric_limits<size_t>::max();
      }
      if (++steps > step_limit) return std::numeric_limits<size_t>::max();
    } while (cur != start);
    return length;
  };

  s.stack.clear();
  for (uint32_t f : s.order) {
    if (face_done[f]) continue;
    uint32_t c = first_halfedge(mesh, twin, f);
    begin_subsequence(c);
    bool first = true;
    for (;;) {
      face_done[face_of(c)] = 1;
      if (!first) {
        const uint32_t o = uint32_t(twin[c]);
        if (he.start(c) != he.end(o) || he.end(c) != he.start(o)) s.flipped[face_of(c)] = 1;
        emit_vertex(he.tip(c));
      }
      first = false;
      const int32_t right = twin[he.next(c)], left = twin[he.prev(c)];
      bool go_n;
      if (!vertex_done[he.tip(c)] && right >= 0) {  // C: the tip is new (its right face always exists)
        vertex_done[he.tip(c)] = 1;
        go_n = true;
      } else if (done(left) && done(right)) {  // E: resume the latest deferred branch, if any
        while (!s.stack.empty() && face_done[face_of(uint32_t(s.stack.back()))]) s.stack.pop_back();
        if (s.stack.empty()) break;
        c = uint32_t(s.stack.back());
        s.stack.pop_back();
        begin_subsequence(c);
        first = true;
        continue;
      } else if (done(left) || done(right)) {  // L or R: one way on
        go_n = done(left);
      } else {  // S: continue on one side, start the other later as a new sub-sequence
        go_n = !policy_.shorter_loop_first ||
               loop_length(uint32_t(right), true) < loop_length(uint32_t(left), false);
        s.stack.push_back(go_n ? left : right);
      }
      out.push_back(go_n ? token::kN : token::kP);
      c = uint32_t(go_n ? right : left);
    }
  }
  return subsequences;
}

}  // namespace edgebench
