// The half-edge traversal behind the edgerunner and meto tokenizers (SPEC 3): one engine, the
// policy decides twins, flips, the face order, the start edge and the S-case branch order.
// Phases: build_twins -> order_faces -> Walk::run (sub-sequence by sub-sequence).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "halfedge_mesh.h"

namespace edgebench {
namespace {
using namespace detail;

// Half-edge view honouring per-face flips (only the meto policy ever flips a face). A corner
// table: opposite(h) is the corner of h's face that h does not touch (what meto calls the
// half-edge's vertex `v`), start and end are h's own endpoints.
struct HalfEdges {
  const uint32_t* tri;
  const uint8_t* flipped;

  uint32_t opposite(uint32_t h) const { return tri[h]; }
  uint32_t start(uint32_t h) const { return tri[flipped[face_of(h)] ? prev_of(h) : next_of(h)]; }
  uint32_t end(uint32_t h) const { return tri[flipped[face_of(h)] ? next_of(h) : prev_of(h)]; }
  uint32_t next(uint32_t h) const { return flipped[face_of(h)] ? prev_of(h) : next_of(h); }
  uint32_t prev(uint32_t h) const { return flipped[face_of(h)] ? next_of(h) : prev_of(h); }
};

// Face centroid key in meto's order (y, then z, then x), on coordinate sums of `bits` bits
// each: the sums order exactly as meto's float centroids do, since every sum is an integer
// below 2^bits (3 x 32762 < 2^18).
uint64_t centroid_key(const QuantizedMesh& m, uint32_t f, int bits) {
  uint64_t sum[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) sum[a] += m.coords[3 * size_t(m.faces[3 * f + k]) + a];
  return sum[1] << 2 * bits | sum[2] << bits | sum[0];
}

// meto's half-edge order inside a face: border first, then by opposite-corner-to-twin's-opposite
// distance, with the comparator exactly as the release writes it (it says "less" for two
// borders both ways), run through libstdc++'s insertion sort for three elements. Only the
// first one is ever used.
uint32_t meto_first_halfedge(const QuantizedMesh& m, const int32_t* twin, uint32_t f) {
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

uint32_t start_halfedge(StartEdge rule, const QuantizedMesh& m, const int32_t* twin, uint32_t f) {
  return rule == StartEdge::MetoBorderFirst ? meto_first_halfedge(m, twin, f) : 3 * f;
}

// s.component[f] = edge-connected component of f (across twins), numbered in the order of
// s.keyed. Returns the number of components. O(F).
uint32_t label_components(const int32_t* twin, TraversalScratch& s) {
  const size_t F = s.keyed.size();
  s.component.assign(F, -1);
  int32_t components = 0;
  for (const FaceKey& fk : s.keyed) {
    if (s.component[fk.face] >= 0) continue;
    s.stack.assign(1, int32_t(fk.face));
    s.component[fk.face] = components;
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
  return uint32_t(components);
}

// Whether two faces of one component may have equal centroid keys (s.keyed is sorted by key,
// so equal keys are neighbours). Runs of more than 16 equal keys answer yes unchecked: O(F).
bool component_has_equal_keys(const TraversalScratch& s) {
  const std::vector<FaceKey>& keyed = s.keyed;
  for (size_t i = 1, run = 1; i < keyed.size(); ++i) {
    run = keyed[i].key == keyed[i - 1].key ? run + 1 : 1;
    if (run == 1) continue;
    if (run > 16) return true;
    for (size_t j = i - run + 1; j < i; ++j)
      if (s.component[keyed[j].face] == s.component[keyed[i].face]) return true;
  }
  return false;
}

// s.order = the faces by (component, centroid), from s.keyed sorted by centroid. Unless two
// faces of one component have equal keys that order is unique, and a stable counting sort by
// component finds it in O(F); otherwise std::sort decides, seeing the comparisons meto's
// std::sort sees.
void order_by_component(uint32_t components, TraversalScratch& s) {
  std::vector<FaceKey>& keyed = s.keyed;
  const bool ties = component_has_equal_keys(s);
  const int32_t* comp = s.component.data();
  s.order.resize(keyed.size());
  if (ties) {
    std::sort(keyed.begin(), keyed.end(), [comp](const FaceKey& a, const FaceKey& b) {
      return comp[a.face] != comp[b.face] ? comp[a.face] < comp[b.face] : a.key < b.key;
    });
    for (size_t i = 0; i < keyed.size(); ++i) s.order[i] = keyed[i].face;
    return;
  }
  s.count.assign(components + 1, 0);
  for (const FaceKey& fk : keyed) ++s.count[uint32_t(comp[fk.face]) + 1];
  for (uint32_t c = 1; c <= components; ++c) s.count[c] += s.count[c - 1];
  for (const FaceKey& fk : keyed) s.order[s.count[uint32_t(comp[fk.face])]++] = fk.face;
}

// Sorts (36-bit key << 28 | face) integers, faces ascending within a key. From 1,024 faces on,
// three stable counting passes over 12-bit digits of the key beat std::sort.
void sort_packed(std::vector<uint64_t>& v, std::vector<uint64_t>& tmp) {
  if (v.size() < 1024) return std::sort(v.begin(), v.end());
  tmp.resize(v.size());
  uint32_t count[4096];
  for (int shift = 28; shift < 64; shift += 12) {
    std::fill(std::begin(count), std::end(count), 0u);
    for (uint64_t x : v) ++count[(x >> shift) & 4095];
    uint32_t sum = 0;
    for (uint32_t& c : count) sum += std::exchange(c, sum);
    for (uint64_t x : v) tmp[count[(x >> shift) & 4095]++] = x;
    v.swap(tmp);
  }
}

// s.keyed = the faces sorted by centroid key as meto's std::sort of face pointers sorts them.
// std::sort on (key, face) pairs sees the same comparisons, so equal keys end up where meto puts
// them. Without equal keys the order is unique: then one sort of packed 64-bit integers (key,
// face) finds it faster (bins <= 1024: each coordinate sum fits 12 bits).
void sort_by_centroid(const QuantizedMesh& mesh, TraversalScratch& s) {
  const uint32_t F = uint32_t(mesh.face_count());
  s.keyed.resize(F);
  if (mesh.bins <= 1024 && F < (1u << 28)) {
    s.packed.resize(F);
    for (uint32_t f = 0; f < F; ++f) s.packed[f] = centroid_key(mesh, f, 12) << 28 | f;
    sort_packed(s.packed, s.radix);
    bool ties = false;
    for (uint32_t i = 1; i < F && !ties; ++i) ties = s.packed[i] >> 28 == s.packed[i - 1] >> 28;
    if (!ties) {
      for (uint32_t i = 0; i < F; ++i) s.keyed[i] = {s.packed[i] >> 28, uint32_t(s.packed[i] & ((1u << 28) - 1))};
      return;
    }
  }
  for (uint32_t f = 0; f < F; ++f) s.keyed[f] = {centroid_key(mesh, f, 18), f};
  std::sort(s.keyed.begin(), s.keyed.end(), [](const FaceKey& a, const FaceKey& b) { return a.key < b.key; });
}

// s.order = the order in which faces are tried as sub-sequence starts.
void order_faces(FaceOrder rule, const QuantizedMesh& mesh, const int32_t* twin, TraversalScratch& s) {
  const uint32_t F = uint32_t(mesh.face_count());
  if (rule == FaceOrder::AsGiven) {
    s.order.resize(F);
    for (uint32_t f = 0; f < F; ++f) s.order[f] = f;
    s.component.assign(F, 0);  // not needed for this order: one label for all faces
    s.components = 1;
    return;
  }
  // meto: by centroid, components labelled in that order, then by (component, centroid).
  sort_by_centroid(mesh, s);
  s.components = label_components(twin, s);
  order_by_component(s.components, s);
}

// One traversal over the whole mesh: emits the tokens and records flips, face by face.
class Walk {
 public:
  Walk(const QuantizedMesh& mesh, const TraversalPolicy& policy, TraversalScratch& s, Tokens& out)
      : mesh_(mesh), policy_(policy), s_(s), out_(out), twin_(s.twin.data()), step_limit_(6 * mesh.face_count() + 16) {
    s.flipped.assign(mesh.face_count(), 0);
    s.face_visited.assign(mesh.face_count(), 0);
    s.vertex_visited.assign(mesh.vertex_count(), 0);
    he_ = HalfEdges{mesh.faces.data(), s.flipped.data()};
  }

  // Every face, sub-sequences started in s.order. Returns the number of sub-sequences.
  size_t run();

  bool done(int32_t h) const { return h < 0 || s_.face_visited[face_of(uint32_t(h))]; }
  int32_t twin(uint32_t h) const { return twin_[h]; }
  // Whether h's twin lies in a face not visited yet.
  bool crossable(uint32_t h) const { return !done(twin_[h]); }
  size_t step_limit() const { return step_limit_; }

 private:
  void emit_vertex(uint32_t v) {
    const uint16_t* c = &mesh_.coords[3 * size_t(v)];
    out_.insert(out_.end(), {token::kCoord0 + c[0], token::kCoord0 + c[1], token::kCoord0 + c[2]});
  }
  void begin_subsequence(uint32_t c) {
    out_.push_back(token::kB);
    emit_vertex(he_.opposite(c));
    emit_vertex(he_.start(c));
    emit_vertex(he_.end(c));
    s_.vertex_visited[he_.start(c)] = s_.vertex_visited[he_.end(c)] = 1;
    ++subsequences_;
  }
  void visit_face(uint32_t f) { s_.face_visited[f] = 1; }
  // Entering c's face across its twin: the face is flipped when it runs the same way as the twin.
  void enter_face(uint32_t c) {
    const uint32_t o = uint32_t(twin_[c]);
    if (he_.start(c) != he_.end(o) || he_.end(c) != he_.start(o)) s_.flipped[face_of(c)] = 1;
    emit_vertex(he_.opposite(c));
  }
  bool right_loop_shorter(uint32_t right, uint32_t left) const;
  // The sub-sequence from start half-edge c, deferred S branches included.
  void traverse_from(uint32_t c);

  const QuantizedMesh& mesh_;
  const TraversalPolicy& policy_;
  TraversalScratch& s_;
  Tokens& out_;
  const int32_t* twin_;
  size_t step_limit_;
  HalfEdges he_{};
  size_t subsequences_ = 0;
};

// Walks one border loop of the unvisited region, one border edge per advance(), as meto
// measures loops. Every half-edge it visits lies in an unvisited face, and only visited faces
// are ever flipped, so it steps with the plain next/previous.
class LoopWalker {
 public:
  LoopWalker(const Walk& walk, uint32_t start, bool forward) : w_(walk), start_(start), cur_(start), forward_(forward) {}
  bool closed() const { return closed_; }
  bool at(uint32_t h) const { return cur_ == h; }
  void advance() {
    cur_ = step(cur_);
    while (w_.crossable(cur_)) {
      cur_ = step(uint32_t(w_.twin(cur_)));
      if (++steps_ > w_.step_limit()) throw std::logic_error("meto loop walk did not close: twins are not symmetric");
    }
    closed_ = cur_ == start_;
  }

 private:
  uint32_t step(uint32_t h) const { return forward_ ? next_of(h) : prev_of(h); }
  const Walk& w_;
  uint32_t start_, cur_;
  bool forward_;
  bool closed_ = false;
  size_t steps_ = 0;
};

// meto's S rule: whether the border loop through `right`, walked forward, is shorter than the
// one through `left`, walked backward (equal: not shorter). meto walks both loops whole; three
// walks in step give the same answer, because every loop is a cycle, whatever the winding:
// - A forward walk moves from half-edge y (in an unvisited face) to next(twin(y)) when y's twin
//   lies in an unvisited face, else to next(y). Twins are symmetric (build_twins pairs two
//   half-edges with each other), so two half-edges never move to the same one: next(twin(y)) =
//   next(z) would make z = twin(y) a half-edge whose twin y is unvisited, which z is not. A
//   one-to-one map of the finite half-edges of unvisited faces cycles back to where it began:
//   every loop closes within 3F steps (more is a bug: the walker throws).
// - Walking backward retraces the same moves in reverse, so the backward loop through left is
//   its forward cycle the other way round, with the same length.
// So right's cycle walked both ways meets left after the shorter way between them, if they
// share a cycle (equal lengths); otherwise the first walk to close is on the shorter cycle.
// Cost: three times the shorter of the way between the starts and the shorter loop; meto's is
// the sum of both loops.
bool Walk::right_loop_shorter(uint32_t right, uint32_t left) const {
  LoopWalker r(*this, right, true), r_back(*this, right, false), l(*this, left, false);
  for (;;) {
    r.advance();
    r_back.advance();
    l.advance();
    if (r.at(left) || r_back.at(left)) return false;
    if (r.closed() || l.closed()) return !l.closed();
  }
}

void Walk::traverse_from(uint32_t c) {
  uint8_t* face_done = s_.face_visited.data();
  uint8_t* vertex_done = s_.vertex_visited.data();
  begin_subsequence(c);
  bool first = true;
  for (;;) {
    visit_face(face_of(c));
    if (!first) enter_face(c);
    first = false;
    const int32_t right = twin_[he_.next(c)], left = twin_[he_.prev(c)];
    bool go_n;
    if (!vertex_done[he_.opposite(c)] && right >= 0) {  // C: the corner is new (its right face always exists)
      vertex_done[he_.opposite(c)] = 1;
      go_n = true;
    } else if (done(left) && done(right)) {  // E: resume the latest deferred branch, if any
      while (!s_.stack.empty() && face_done[face_of(uint32_t(s_.stack.back()))]) s_.stack.pop_back();
      if (s_.stack.empty()) return;
      c = uint32_t(s_.stack.back());
      s_.stack.pop_back();
      begin_subsequence(c);
      first = true;
      continue;
    } else if (done(left) || done(right)) {  // L or R: one way on
      go_n = done(left);
    } else {  // S: continue on one side, start the other later as a new sub-sequence
      go_n = !policy_.shorter_loop_first || right_loop_shorter(uint32_t(right), uint32_t(left));
      s_.stack.push_back(go_n ? left : right);
    }
    out_.push_back(go_n ? token::kN : token::kP);
    c = uint32_t(go_n ? right : left);
  }
}

size_t Walk::run() {
  const uint32_t F = uint32_t(mesh_.face_count());
  for (uint32_t h = 0; h < 3 * F; ++h)  // border vertices count as visited (SPEC 3)
    if (twin_[h] < 0) s_.vertex_visited[he_.start(h)] = s_.vertex_visited[he_.end(h)] = 1;
  out_.reserve(size_t(F) * 5 + 16);
  s_.stack.clear();
  for (uint32_t f : s_.order)
    if (!s_.face_visited[f]) traverse_from(start_halfedge(policy_.start_edge, mesh_, twin_, f));
  return subsequences_;
}

}  // namespace

HalfEdgeEncoder::HalfEdgeEncoder(TraversalPolicy policy)
    : policy_(policy), scratch_(std::make_unique<detail::TraversalScratch>()) {}
HalfEdgeEncoder::~HalfEdgeEncoder() = default;
HalfEdgeEncoder::HalfEdgeEncoder(HalfEdgeEncoder&&) noexcept = default;
HalfEdgeEncoder& HalfEdgeEncoder::operator=(HalfEdgeEncoder&&) noexcept = default;

size_t HalfEdgeEncoder::flipped_faces() const {
  return size_t(std::count(scratch_->flipped.begin(), scratch_->flipped.end(), uint8_t(1)));
}

size_t HalfEdgeEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  detail::check_tokenizer_input(mesh);
  out.clear();
  TraversalScratch& s = *scratch_;
  s.flipped.clear();
  if (mesh.face_count() == 0) return 0;
  build_twins(mesh.faces, mesh.vertex_count(), policy_.twins, s.twin, s.edges);
  order_faces(policy_.face_order, mesh, s.twin.data(), s);
  return Walk(mesh, policy_, s, out).run();
}

}  // namespace edgebench
