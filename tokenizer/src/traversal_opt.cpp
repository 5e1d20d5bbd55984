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

#include "halfedge_mesh.h"

namespace edgebench {
namespace {
using namespace detail;

constexpr int kBuckets = 4;  // degrees 0, 1, 2, 3 or more

}  // namespace

namespace detail {
struct StripScratch {
  std::vector<uint32_t> order, count, group, group_begin, degree;
  std::vector<uint64_t> keys;
  std::vector<uint8_t> visited;
  std::array<std::vector<uint32_t>, kBuckets> buckets;
};
}  // namespace detail

StripEncoder::StripEncoder() : scratch_(std::make_unique<detail::StripScratch>()) {}
StripEncoder::~StripEncoder() = default;
StripEncoder::StripEncoder(StripEncoder&&) noexcept = default;
StripEncoder& StripEncoder::operator=(StripEncoder&&) noexcept = default;

size_t OptimizedEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  size_t best = strips_.encode(mesh, out);
  flipped_ = 0;
  auto consider = [&](HalfEdgeEncoder& encoder) {
    const size_t n = encoder.encode(mesh, candidate_);
    if (n >= best) return;
    best = n;
    out.swap(candidate_);
    flipped_ = encoder.flipped_faces();
  };
  consider(edgerunner_);
  consider(meto_);
  return best;
}

size_t StripEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  check_tokenizer_input(mesh);
  StripScratch& s = *scratch_;
  out.clear();
  const uint32_t F = uint32_t(mesh.face_count());
  if (F == 0) return 0;
  const uint32_t* tri = mesh.faces.data();
  auto start = [tri](uint32_t h) { return tri[next_of(h)]; };
  auto end = [tri](uint32_t h) { return tri[prev_of(h)]; };

  // Half-edges grouped by undirected edge; partners of h are the members of its group that
  // run the other way.
  sort_halfedges_by_edge(mesh.faces, mesh.vertex_count(), s.order, s.keys, s.count);
  s.group.assign(3 * size_t(F), 0);  // half-edge -> its group
  s.group_begin.clear();
  for (uint32_t i = 0; i < s.order.size();) {
    uint32_t j = i + 1;
    while (j < s.order.size() && s.keys[j] == s.keys[i]) ++j;
    for (uint32_t k = i; k < j; ++k) s.group[s.order[k]] = uint32_t(s.group_begin.size());
    s.group_begin.push_back(i);
    i = j;
  }
  s.group_begin.push_back(uint32_t(s.order.size()));
  auto for_each_partner = [&](uint32_t h, auto&& fn) {
    const uint32_t g = s.group[h];
    for (uint32_t k = s.group_begin[g]; k < s.group_begin[g + 1]; ++k) {
      const uint32_t p = s.order[k];
      if (face_of(p) != face_of(h) && start(p) == end(h) && end(p) == start(h)) fn(p);
    }
  };

  s.visited.assign(F, 0);
  s.degree.assign(F, 0);
  for (uint32_t h = 0; h < 3 * F; ++h) for_each_partner(h, [&](uint32_t) { ++s.degree[face_of(h)]; });
  for (auto& b : s.buckets) b.clear();
  auto bucket_of = [&](uint32_t f) { return std::min<uint32_t>(s.degree[f], kBuckets - 1); };
  for (uint32_t f = F; f-- > 0;) s.buckets[bucket_of(f)].push_back(f);  // face 0 on top among equals

  auto visit = [&](uint32_t f) {
    s.visited[f] = 1;
    for (uint32_t h = 3 * f; h < 3 * f + 3; ++h)
      for_each_partner(h, [&](uint32_t p) {
        const uint32_t g = face_of(p);
        if (s.visited[g]) return;
        --s.degree[g];
        s.buckets[bucket_of(g)].push_back(g);  // lazy: stale entries are skipped when popped
      });
  };
  // The unvisited partner across h's edge with the fewest unvisited neighbours, or -1.
  auto best_partner = [&](uint32_t h) {
    int64_t best = -1;
    for_each_partner(h, [&](uint32_t p) {
      if (!s.visited[face_of(p)] && (best < 0 || s.degree[face_of(p)] < s.degree[face_of(uint32_t(best))])) best = p;
    });
    return best;
  };
  // An unvisited face of the lowest degree; entries whose degree changed are refiled.
  auto pick_start = [&]() -> uint32_t {
    for (;;) {
      int b = 0;
      while (b < kBuckets && s.buckets[b].empty()) ++b;
      if (b == kBuckets) {  // unreachable: every unvisited face has an entry in its bucket
        for (uint32_t f = 0; f < F; ++f)
          if (!s.visited[f]) return f;
      }
      const uint32_t f = s.buckets[b].back();
      s.buckets[b].pop_back();
      if (s.visited[f]) continue;
      if (int(bucket_of(f)) == b) return f;
      s.buckets[bucket_of(f)].push_back(f);
    }
  };
  auto emit_vertex = [&](uint32_t v) {
    const uint16_t* c = &mesh.coords[3 * size_t(v)];
    out.insert(out.end(), {token::kCoord0 + c[0], token::kCoord0 + c[1], token::kCoord0 + c[2]});
  };

  out.reserve(size_t(F) * 5 + 16);
  size_t subsequences = 0;
  for (uint32_t remaining = F; remaining > 0;) {
    const uint32_t f = pick_start();
    // Start on the edge whose neighbour we can afford to leave: the start face's own edge cannot
    // be crossed, so pick the one without an unvisited partner, else the busiest neighbour.
    uint32_t c = 3 * f;
    int64_t worst = -1;
    for (uint32_t h = 3 * f; h < 3 * f + 3; ++h) {
      const int64_t p = best_partner(h);
      const int64_t score = p < 0 ? 1 << 30 : int64_t(s.degree[face_of(uint32_t(p))]);
      if (score > worst) worst = score, c = h;
    }
    out.push_back(token::kB);
    emit_vertex(tri[c]);
    emit_vertex(start(c));
    emit_vertex(end(c));
    ++subsequences;
    visit(f);
    --remaining;
    for (;;) {
      const int64_t right = best_partner(next_of(c)), left = best_partner(prev_of(c));
      if (right < 0 && left < 0) break;
      const bool go_n = left < 0 || (right >= 0 && s.degree[face_of(uint32_t(right))] <= s.degree[face_of(uint32_t(left))]);
      out.push_back(go_n ? token::kN : token::kP);
      c = uint32_t(go_n ? right : left);
      emit_vertex(tri[c]);
      visit(face_of(c));
      --remaining;
    }
  }
  return subsequences;
}

}  // namespace edgebench
