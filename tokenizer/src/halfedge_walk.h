// The half-edge walk behind the edgerunner and meto tokenizers (SPEC 3), generic over what it
// reports its faces to: EdgeRunner's tokens (TokenSink) or another coding of the same faces
// (edgerunner-compact's). traversal.cpp builds the twins and the face order it walks.
#pragma once
#include <cstdint>
#include <stdexcept>

#include "halfedge_mesh.h"

namespace edgebench::detail {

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

// s.order = meto's own order of equal centroid keys inside components (traversal.cpp).
void make_order_exact(const QuantizedMesh& mesh, TraversalScratch& s);

// The half-edge a sub-sequence starting at face f begins with (traversal.cpp).
uint32_t start_halfedge(StartEdge rule, const QuantizedMesh& m, const int32_t* twin, uint32_t f);

// One traversal over the whole mesh: reports its faces to the sink and records flips, face by face.
template <class Sink>
class Walk {
 public:
  Walk(const QuantizedMesh& mesh, const TraversalPolicy& policy, TraversalScratch& s, Sink& out)
      : mesh_(mesh), policy_(policy), s_(s), out_(out), twin_(s.twin.data()), step_limit_(6 * mesh.face_count() + 16) {
    s.flipped.assign(mesh.face_count(), 0);
    s.face_visited.assign(mesh.face_count(), 0);
    s.vertex_visited.assign(mesh.vertex_count(), 0);
    he_ = HalfEdges{mesh.faces.data(), s.flipped.data()};
  }

  // Every face, sub-sequences started in s.order. Returns the number of sub-sequences.
  size_t run();

  bool done(int32_t h) const { return h < 0 || s_.face_visited[face_of(uint32_t(h))]; }
  // next_of / prev_of of each half-edge's twin, -1 at a border: where a loop walk goes when it
  // crosses (filled at the first S case that measures loops).
  const int32_t* across(bool forward) const { return forward ? s_.next_across.data() : s_.prev_across.data(); }
  size_t step_limit() const { return step_limit_; }

 private:
  void begin_subsequence(uint32_t c) {
    out_.begin(he_.opposite(c), he_.start(c), he_.end(c));
    s_.vertex_visited[he_.start(c)] = s_.vertex_visited[he_.end(c)] = 1;
    ++subsequences_;
  }
  void visit_face(uint32_t f) { s_.face_visited[f] = 1; }
  // Entering c's face across its twin: the face is flipped when it runs the same way as the twin.
  void enter_face(uint32_t c) {
    const uint32_t o = uint32_t(twin_[c]);
    if (he_.start(c) != he_.end(o) || he_.end(c) != he_.start(o)) s_.flipped[face_of(c)] = 1;
    out_.step(went_n_, he_.opposite(c));
  }
  bool right_loop_shorter(uint32_t right, uint32_t left);
  // The sub-sequence from start half-edge c, deferred S branches included.
  void traverse_from(uint32_t c);

  const QuantizedMesh& mesh_;
  const TraversalPolicy& policy_;
  TraversalScratch& s_;
  Sink& out_;
  const int32_t* twin_;
  size_t step_limit_;
  HalfEdges he_{};
  size_t subsequences_ = 0;
  bool across_filled_ = false;
  bool went_n_ = true;  // the last step's control: N (across the next half-edge's twin) or P
};

// Walks one border loop of the unvisited region, one border edge per advance(), as meto
// measures loops. Every half-edge it visits lies in an unvisited face, and only visited faces
// are ever flipped, so it steps with the plain next/previous.
template <class Sink>
class LoopWalker {
 public:
  LoopWalker(const Walk<Sink>& walk, uint32_t start, bool forward)
      : w_(walk), across_(walk.across(forward)), start_(start), cur_(start), forward_(forward) {}
  bool closed() const { return closed_; }
  bool at(uint32_t h) const { return cur_ == h; }
  // Crossing y's twin goes to across_[y], which lies in the twin's face: it is crossed when
  // that face is unvisited. One load a crossing on the chain from one step to the next (the
  // walk is latency-bound: 88% of a long strip's encode).
  void advance() {
    cur_ = step(cur_);
    for (int32_t to; (to = across_[cur_]) >= 0 && !w_.done(to);) {
      cur_ = uint32_t(to);
      if (++steps_ > w_.step_limit()) throw std::logic_error("meto loop walk did not close: twins are not symmetric");
    }
    closed_ = cur_ == start_;
  }

 private:
  uint32_t step(uint32_t h) const { return forward_ ? next_of(h) : prev_of(h); }
  const Walk<Sink>& w_;
  const int32_t* across_;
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
template <class Sink>
bool Walk<Sink>::right_loop_shorter(uint32_t right, uint32_t left) {
  if (!across_filled_) {
    const uint32_t n = uint32_t(3 * mesh_.face_count());
    s_.next_across.resize(n), s_.prev_across.resize(n);
    for (uint32_t h = 0; h < n; ++h) {
      const int32_t t = twin_[h];
      s_.next_across[h] = t < 0 ? -1 : int32_t(next_of(uint32_t(t)));
      s_.prev_across[h] = t < 0 ? -1 : int32_t(prev_of(uint32_t(t)));
    }
    across_filled_ = true;
  }
  LoopWalker<Sink> r(*this, right, true), r_back(*this, right, false), l(*this, left, false);
  for (;;) {
    r.advance();
    r_back.advance();
    l.advance();
    if (r.at(left) || r_back.at(left)) return false;
    if (r.closed() || l.closed()) return !l.closed();
  }
}

template <class Sink>
void Walk<Sink>::traverse_from(uint32_t c) {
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
    went_n_ = go_n;
    c = uint32_t(go_n ? right : left);
  }
}

template <class Sink>
size_t Walk<Sink>::run() {
  const uint32_t F = uint32_t(mesh_.face_count());
  for (uint32_t h = 0; h < 3 * F; ++h)  // border vertices count as visited (SPEC 3)
    if (twin_[h] < 0) s_.vertex_visited[he_.start(h)] = s_.vertex_visited[he_.end(h)] = 1;
  s_.stack.clear();
  for (size_t i = 0; i < F; ++i) {
    // A run of equal keys with two unvisited faces: which starts first is meto's sort's
    // choice. Up to here the two orders walked alike (every earlier run had at most one face
    // left, started wherever it stood), so the walk goes on in meto's order from i.
    if (!s_.order_exact && s_.tie_end[i] != 0) {
      int unvisited = 0;
      for (size_t j = i; j < s_.tie_end[i] && unvisited < 2; ++j) unvisited += !s_.face_visited[s_.order[j]];
      if (unvisited == 2) make_order_exact(mesh_, s_);
    }
    const uint32_t f = s_.order[i];
    if (!s_.face_visited[f]) traverse_from(start_halfedge(policy_.start_edge, mesh_, twin_, f));
  }
  return subsequences_;
}

}  // namespace edgebench::detail

namespace edgebench {

// A sink has begin(v0, v1, v2) for a sub-sequence's first face (its corners in sequence
// order) and step(n, w) for each next face: its control (N: across the current face's next
// edge, else P) and new corner, as SPEC 3's decoder rebuilds them.
template <class Sink>
size_t HalfEdgeEncoder::walk(const QuantizedMesh& mesh, Sink& sink) {
  if (!prepare_walk(mesh)) return 0;
  return detail::Walk<Sink>(mesh, policy_, *scratch_, sink).run();
}

}  // namespace edgebench
