// Strips for edgerunner-opt: a different walk for the same decoder. Any walk that moves from a face to an
// unvisited neighbour across its next (N) or previous (P) edge decodes with the standard
// detokenizer, so the encoder is free to choose where sub-sequences start and which way they
// turn. We build long generalized triangle strips greedily (in the spirit of SGI's tomesh and
// Warnsdorff's rule): start where the fewest unvisited neighbours remain, and always step to the
// neighbour with the fewest unvisited neighbours left. Neighbours are faces that share an edge
// in the opposite direction, every such face on a non-manifold edge included, so no face is
// ever flipped. Linear time: a bucket queue by degree, updated as faces are visited.
#include <algorithm>
#include <array>

#include "edgebench/core/edge_groups.h"
#include "halfedge_mesh.h"

namespace edgebench {
namespace {
using namespace detail;

constexpr int kBuckets = 4;  // degrees 0, 1, 2, 3 or more

}  // namespace

namespace detail {
struct StripScratch {
  EdgeGroups edges;
  std::vector<uint32_t> group, group_begin, degree;
  std::vector<uint8_t> visited, flipped;
  std::array<std::vector<uint32_t>, kBuckets> buckets;
};
}  // namespace detail

StripEncoder::StripEncoder(bool allow_flips) : scratch_(std::make_unique<detail::StripScratch>()), allow_flips_(allow_flips) {}
StripEncoder::~StripEncoder() = default;
StripEncoder::StripEncoder(StripEncoder&&) noexcept = default;
StripEncoder& StripEncoder::operator=(StripEncoder&&) noexcept = default;

size_t OptimizedEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  size_t best = strips_.encode(mesh, out);
  flipped_ = 0;
  auto consider = [&](auto& encoder, size_t n) {
    if (n >= best) return;
    best = n;
    out.swap(candidate_);
    flipped_ = encoder.flipped_faces();
  };
  consider(edgerunner_, edgerunner_.encode(mesh, candidate_));
  const size_t meto = meto_.encode(mesh, meto_tokens_);
  if (best <= meto) return best;  // the winding kept, and no more sub-sequences than meto
  // Only a walk that flips faces gets below meto here: the fewer of flipping strips and meto.
  best = meto;
  out.swap(meto_tokens_);
  flipped_ = meto_.flipped_faces();
  consider(flipping_strips_, flipping_strips_.encode(mesh, candidate_));
  return best;
}

namespace {

// One strip walk over the whole mesh (StripEncoder::encode's state). With `allow_flips`, a
// strip may also cross to a face that runs the same way across an edge, which it then enters
// flipped (as meto does), so inconsistently wound meshes need no more strips than consistent
// ones.
class StripWalk {
 public:
  StripWalk(const QuantizedMesh& mesh, StripScratch& s, Tokens& out, bool allow_flips)
      : mesh_(mesh), tri_(mesh.faces.data()), s_(s), out_(out), allow_flips_(allow_flips) {}

  // Every face, strip by strip. Returns the number of strips (sub-sequences).
  size_t run();

 private:
  // Half-edge h's endpoints and neighbours as the walk sees its face (reversed when flipped).
  bool flipped(uint32_t h) const { return s_.flipped[face_of(h)] != 0; }
  uint32_t start(uint32_t h) const { return tri_[flipped(h) ? prev_of(h) : next_of(h)]; }
  uint32_t end(uint32_t h) const { return tri_[flipped(h) ? next_of(h) : prev_of(h)]; }
  uint32_t next(uint32_t h) const { return flipped(h) ? prev_of(h) : next_of(h); }
  uint32_t prev(uint32_t h) const { return flipped(h) ? next_of(h) : prev_of(h); }
  // Partners of h: the half-edges of other faces on h's edge that run the other way (every
  // such face on a non-manifold edge included), and with flips those that run the same way.
  template <typename Fn>
  void for_each_partner(uint32_t h, Fn&& fn) const {
    const uint32_t g = s_.group[h];
    for (uint32_t k = s_.group_begin[g]; k < s_.group_begin[g + 1]; ++k) {
      const uint32_t p = s_.edges.halfedges[k];
      if (face_of(p) != face_of(h) && (allow_flips_ || (start(p) == end(h) && end(p) == start(h)))) fn(p);
    }
  }
  uint32_t bucket_of(uint32_t f) const { return std::min<uint32_t>(s_.degree[f], kBuckets - 1); }
  void group_halfedges_by_edge();
  void count_unvisited_neighbours();
  void visit(uint32_t f);
  int64_t best_partner(uint32_t h) const;
  uint32_t pick_start();
  uint32_t start_halfedge(uint32_t f) const;
  // Crossing from e to its partner p: p's face is flipped when it runs the same way as e.
  void enter(uint32_t e, uint32_t p) { s_.flipped[face_of(p)] = !(start(p) == end(e) && end(p) == start(e)); }
  void emit_vertex(uint32_t v) {
    const uint16_t* c = &mesh_.coords[3 * size_t(v)];
    out_.insert(out_.end(), {token::kCoord0 + c[0], token::kCoord0 + c[1], token::kCoord0 + c[2]});
  }

  const QuantizedMesh& mesh_;
  const uint32_t* tri_;
  StripScratch& s_;
  Tokens& out_;
  bool allow_flips_;
};

// s.group[h] = h's edge; the half-edges of edge g are s.edges.halfedges[s.group_begin[g] ...
// s.group_begin[g + 1]).
void StripWalk::group_halfedges_by_edge() {
  edge_groups(mesh_.faces, mesh_.vertex_count(), s_.edges);
  const std::vector<uint32_t>& order = s_.edges.halfedges;
  s_.group.assign(order.size(), 0);
  s_.group_begin.clear();
  for_each_edge_group(s_.edges, [&](size_t first, size_t count) {
    for (size_t k = first; k < first + count; ++k) s_.group[order[k]] = uint32_t(s_.group_begin.size());
    s_.group_begin.push_back(uint32_t(first));
  });
  s_.group_begin.push_back(uint32_t(order.size()));
}

// s.degree[f] = f's partners; every face filed in the bucket of its degree.
void StripWalk::count_unvisited_neighbours() {
  const uint32_t F = uint32_t(mesh_.face_count());
  s_.visited.assign(F, 0);
  s_.flipped.assign(F, 0);
  s_.degree.assign(F, 0);
  for (uint32_t h = 0; h < 3 * F; ++h) for_each_partner(h, [&](uint32_t) { ++s_.degree[face_of(h)]; });
  for (auto& b : s_.buckets) b.clear();
  for (uint32_t f = F; f-- > 0;) s_.buckets[bucket_of(f)].push_back(f);  // face 0 on top among equals
}

void StripWalk::visit(uint32_t f) {
  s_.visited[f] = 1;
  for (uint32_t h = 3 * f; h < 3 * f + 3; ++h)
    for_each_partner(h, [&](uint32_t p) {
      const uint32_t g = face_of(p);
      if (s_.visited[g]) return;
      --s_.degree[g];
      s_.buckets[bucket_of(g)].push_back(g);  // lazy: stale entries are skipped when popped
    });
}

// The unvisited partner across h's edge with the fewest unvisited neighbours, or -1.
int64_t StripWalk::best_partner(uint32_t h) const {
  int64_t best = -1;
  for_each_partner(h, [&](uint32_t p) {
    if (!s_.visited[face_of(p)] && (best < 0 || s_.degree[face_of(p)] < s_.degree[face_of(uint32_t(best))])) best = p;
  });
  return best;
}

// An unvisited face of the lowest degree; entries whose degree changed are refiled.
uint32_t StripWalk::pick_start() {
  for (;;) {
    int b = 0;
    while (b < kBuckets && s_.buckets[b].empty()) ++b;
    if (b == kBuckets) {  // unreachable: every unvisited face has an entry in its bucket
      for (uint32_t f = 0; f < mesh_.face_count(); ++f)
        if (!s_.visited[f]) return f;
    }
    const uint32_t f = s_.buckets[b].back();
    s_.buckets[b].pop_back();
    if (s_.visited[f]) continue;
    if (int(bucket_of(f)) == b) return f;
    s_.buckets[bucket_of(f)].push_back(f);
  }
}

// Start on the edge whose neighbour we can afford to leave: the start face's own edge cannot be
// crossed, so the one without an unvisited partner, else the busiest neighbour's.
uint32_t StripWalk::start_halfedge(uint32_t f) const {
  uint32_t c = 3 * f;
  int64_t worst = -1;
  for (uint32_t h = 3 * f; h < 3 * f + 3; ++h) {
    const int64_t p = best_partner(h);
    const int64_t score = p < 0 ? 1 << 30 : int64_t(s_.degree[face_of(uint32_t(p))]);
    if (score > worst) worst = score, c = h;
  }
  return c;
}

size_t StripWalk::run() {
  group_halfedges_by_edge();
  count_unvisited_neighbours();
  out_.reserve(mesh_.face_count() * 5 + 16);
  size_t strips = 0;
  for (size_t remaining = mesh_.face_count(); remaining > 0;) {
    uint32_t c = start_halfedge(pick_start());
    out_.push_back(token::kB);
    emit_vertex(tri_[c]);
    emit_vertex(start(c));
    emit_vertex(end(c));
    ++strips;
    visit(face_of(c));
    --remaining;
    for (;;) {  // on across the next (N) or previous (P) edge, to the partner with fewer neighbours
      const int64_t right = best_partner(next(c)), left = best_partner(prev(c));
      if (right < 0 && left < 0) break;
      const bool go_n = left < 0 || (right >= 0 && s_.degree[face_of(uint32_t(right))] <= s_.degree[face_of(uint32_t(left))]);
      out_.push_back(go_n ? token::kN : token::kP);
      const uint32_t e = go_n ? next(c) : prev(c);
      c = uint32_t(go_n ? right : left);
      enter(e, c);
      emit_vertex(tri_[c]);
      visit(face_of(c));
      --remaining;
    }
  }
  return strips;
}

}  // namespace

size_t StripEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  check_tokenizer_input(mesh);
  out.clear();
  if (mesh.face_count() == 0) return 0;
  flipped_ = 0;
  const size_t strips = StripWalk(mesh, *scratch_, out, allow_flips_).run();
  if (allow_flips_) flipped_ = size_t(std::count(scratch_->flipped.begin(), scratch_->flipped.end(), uint8_t(1)));
  return strips;
}

}  // namespace edgebench
