// The half-edge traversal behind the edgerunner and meto tokenizers (SPEC 3): one engine, the
// policy decides twins, flips, the face order, the start edge and the S-case branch order.
// Phases: build_twins -> order_faces (here) -> Walk::run (halfedge_walk.h, sub-sequence by sub-sequence).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "halfedge_walk.h"

namespace edgebench {
namespace {
using namespace detail;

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

// s.component[f] = edge-connected component of f (across twins), numbered in the order of
// s.keyed; s.component_start[c] = c's first face there. Returns the number of components. O(F).
uint32_t label_components(const int32_t* twin, TraversalScratch& s) {
  const size_t F = s.keyed.size();
  s.component.assign(F, -1);
  s.component_start.clear();
  int32_t components = 0;
  for (const FaceKey& fk : s.keyed) {
    if (s.component[fk.face] >= 0) continue;
    s.component_start.push_back(fk.face);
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
// so equal keys are neighbours). Runs of more than 16 equal keys answer yes unchecked (their
// runs are marked, and only the walk decides): O(F).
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

// s.order = the faces by (component, centroid), from s.keyed sorted by centroid, in O(F): a
// stable counting sort by component (equal keys of one component stay in s.keyed's order).
void order_by_component(uint32_t components, TraversalScratch& s) {
  const std::vector<FaceKey>& keyed = s.keyed;
  const int32_t* comp = s.component.data();
  s.order.resize(keyed.size());
  if (components == 1) {  // the centroid order as it is
    for (size_t i = 0; i < keyed.size(); ++i) s.order[i] = keyed[i].face;
    return;
  }
  s.count.assign(components + 1, 0);
  for (const FaceKey& fk : keyed) ++s.count[uint32_t(comp[fk.face]) + 1];
  for (uint32_t c = 1; c <= components; ++c) s.count[c] += s.count[c - 1];
  for (const FaceKey& fk : keyed) s.order[s.count[uint32_t(comp[fk.face])]++] = fk.face;
}

// s.order as meto's std::sort by (component, centroid) leaves it, from s.keyed in meto's
// centroid order: the same comparisons, so equal keys of one component where meto puts them.
void order_by_component_as_meto(TraversalScratch& s) {
  std::vector<FaceKey>& keyed = s.keyed;
  const int32_t* comp = s.component.data();
  std::sort(keyed.begin(), keyed.end(), [comp](const FaceKey& a, const FaceKey& b) {
    return comp[a.face] != comp[b.face] ? comp[a.face] < comp[b.face] : a.key < b.key;
  });
  s.order.resize(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) s.order[i] = keyed[i].face;
}

// s.tie_end[i] = the end of the run of equal (component, key) that begins at s.order[i] when it
// holds two faces or more, else 0.
void mark_ties(const QuantizedMesh& mesh, TraversalScratch& s) {
  const size_t F = s.order.size();
  s.tie_end.assign(F, 0);
  const int32_t* comp = s.component.data();
  for (size_t i = 0; i < F;) {
    const uint64_t key = centroid_key(mesh, s.order[i], 18);
    size_t j = i + 1;
    while (j < F && comp[s.order[j]] == comp[s.order[i]] && centroid_key(mesh, s.order[j], 18) == key) ++j;
    if (j - i > 1) s.tie_end[i] = uint32_t(j);
    i = j;
  }
}

// Sorts (36-bit key << 28 | face) integers, faces ascending within a key (they come in face
// order, and every pass is stable). Stable counting passes over the key's digits beat
// std::sort from 64 faces on: 8-bit digits below 1,024 faces (5 passes with 256 counters),
// 12-bit digits above (3 passes with 4,096); a pass whose digit is the same everywhere is
// skipped. Below 64 faces std::sort.
template <int kBits>
void radix_passes(std::vector<uint64_t>& v, std::vector<uint64_t>& tmp) {
  constexpr uint32_t kDigits = 1u << kBits;
  uint32_t count[kDigits];
  tmp.resize(v.size());
  for (int shift = 28; shift < 64; shift += kBits) {
    std::fill(std::begin(count), std::end(count), 0u);
    for (uint64_t x : v) ++count[(x >> shift) & (kDigits - 1)];
    if (count[(v[0] >> shift) & (kDigits - 1)] == v.size()) continue;  // one digit: already in order
    uint32_t sum = 0;
    for (uint32_t& c : count) sum += std::exchange(c, sum);
    for (uint64_t x : v) tmp[count[(x >> shift) & (kDigits - 1)]++] = x;
    v.swap(tmp);
  }
}

void sort_packed(std::vector<uint64_t>& v, std::vector<uint64_t>& tmp) {
  if (v.size() < 64) return std::sort(v.begin(), v.end());
  if (v.size() < 1024) return radix_passes<8>(v, tmp);
  radix_passes<12>(v, tmp);
}

// s.keyed = the faces sorted by centroid key, faces ascending within equal keys (`ties` set
// when there are any). Packed in 64-bit integers (key << 28 | face) for counting passes when
// bins <= 1024 (each coordinate sum fits 12 bits), else std::sort on (key, face).
void sort_by_centroid(const QuantizedMesh& mesh, TraversalScratch& s, bool& ties) {
  const uint32_t F = uint32_t(mesh.face_count());
  s.keyed.resize(F);
  ties = false;
  if (mesh.bins <= 1024 && F < (1u << 28)) {
    s.packed.resize(F);
    for (uint32_t f = 0; f < F; ++f) s.packed[f] = centroid_key(mesh, f, 12) << 28 | f;
    sort_packed(s.packed, s.radix);
    for (uint32_t i = 0; i < F; ++i) s.keyed[i] = {s.packed[i] >> 28, uint32_t(s.packed[i] & ((1u << 28) - 1))};
  } else {
    for (uint32_t f = 0; f < F; ++f) s.keyed[f] = {centroid_key(mesh, f, 18), f};
    std::sort(s.keyed.begin(), s.keyed.end(), [](const FaceKey& a, const FaceKey& b) { return a.key != b.key ? a.key < b.key : a.face < b.face; });
  }
  for (uint32_t i = 1; i < F && !ties; ++i) ties = s.keyed[i].key == s.keyed[i - 1].key;
}

// s.keyed = the faces sorted by centroid key as meto's std::sort of face pointers sorts them:
// std::sort on the faces in face order comparing keys alone sees the same comparisons, so equal
// keys end up where meto puts them.
void sort_by_centroid_as_meto(const QuantizedMesh& mesh, TraversalScratch& s) {
  const uint32_t F = uint32_t(mesh.face_count());
  s.keyed.resize(F);
  for (uint32_t f = 0; f < F; ++f) s.keyed[f] = {centroid_key(mesh, f, 18), f};
  std::sort(s.keyed.begin(), s.keyed.end(), [](const FaceKey& a, const FaceKey& b) { return a.key < b.key; });
}

// Whether two faces with equal keys are each the first of their component in s.keyed: then
// the order among equal keys decides which component is numbered first.
bool component_starts_share_a_key(const TraversalScratch& s) {
  const std::vector<FaceKey>& keyed = s.keyed;
  const int32_t* comp = s.component.data();
  for (size_t i = 0; i < keyed.size();) {
    size_t j = i + 1, starts = s.component_start[uint32_t(comp[keyed[i].face])] == keyed[i].face;
    for (; j < keyed.size() && keyed[j].key == keyed[i].key; ++j) starts += s.component_start[uint32_t(comp[keyed[j].face])] == keyed[j].face;
    if (starts > 1) return true;
    i = j;
  }
  return false;
}

// s.order = the order in which faces are tried as sub-sequence starts.
void order_faces(FaceOrder rule, const QuantizedMesh& mesh, const int32_t* twin, TraversalScratch& s) {
  const uint32_t F = uint32_t(mesh.face_count());
  s.order_exact = true;
  if (rule == FaceOrder::AsGiven) {
    s.order.resize(F);
    for (uint32_t f = 0; f < F; ++f) s.order[f] = f;
    s.component.assign(F, 0);  // not needed for this order: one label for all faces
    s.components = 1;
    return;
  }
  // meto: by centroid, components labelled in that order, then by (component, centroid). The
  // order among equal keys matters only where two of them start two components (which one is
  // numbered first), or where two of one component are both unvisited when the walk reaches
  // them (which one starts a sub-sequence). The first is known here: meto's own sorts decide
  // then. The second is known only during the walk: the order stays the counting passes' with
  // its runs of equal keys marked, and the walk asks for meto's order when it meets such a
  // run (make_order_exact); before that point both orders walk alike.
  bool ties = false;
  sort_by_centroid(mesh, s, ties);
  s.components = label_components(twin, s);
  if (ties && component_starts_share_a_key(s)) {
    sort_by_centroid_as_meto(mesh, s);
    s.components = label_components(twin, s);
    order_by_component_as_meto(s);
    return;
  }
  order_by_component(s.components, s);
  if (ties && component_has_equal_keys(s)) {
    s.order_exact = false;
    mark_ties(mesh, s);
  }
}

// EdgeRunner's tokens (SPEC 3): B and the first face's corners, then N or P and each next corner.
class TokenSink {
 public:
  TokenSink(const QuantizedMesh& mesh, Tokens& out) : coords_(mesh.coords.data()), out_(out) {
    out.reserve(mesh.face_count() * 5 + 16);
  }
  void begin(uint32_t v0, uint32_t v1, uint32_t v2) {
    out_.push_back(token::kB);
    vertex(v0), vertex(v1), vertex(v2);
  }
  void step(bool n, uint32_t w) {
    out_.push_back(n ? token::kN : token::kP);
    vertex(w);
  }

 private:
  void vertex(uint32_t v) {
    const uint16_t* c = coords_ + 3 * size_t(v);
    // One push_back each: a range insert from a temporary list goes through the stack (perf
    // put 12% of the walk on its reload; a whole pass got no measurably faster).
    out_.push_back(token::kCoord0 + c[0]);
    out_.push_back(token::kCoord0 + c[1]);
    out_.push_back(token::kCoord0 + c[2]);
  }
  const uint16_t* coords_;
  Tokens& out_;
};

}  // namespace

namespace detail {
void make_order_exact(const QuantizedMesh& mesh, TraversalScratch& s) {
  sort_by_centroid_as_meto(mesh, s);  // the components stay as they are: no two start on one key
  order_by_component_as_meto(s);
  s.order_exact = true;
}

uint32_t start_halfedge(StartEdge rule, const QuantizedMesh& m, const int32_t* twin, uint32_t f) {
  return rule == StartEdge::MetoBorderFirst ? meto_first_halfedge(m, twin, f) : 3 * f;
}
}  // namespace detail

HalfEdgeEncoder::HalfEdgeEncoder(TraversalPolicy policy)
    : policy_(policy), scratch_(std::make_unique<detail::TraversalScratch>()) {}
HalfEdgeEncoder::~HalfEdgeEncoder() = default;
HalfEdgeEncoder::HalfEdgeEncoder(HalfEdgeEncoder&&) noexcept = default;
HalfEdgeEncoder& HalfEdgeEncoder::operator=(HalfEdgeEncoder&&) noexcept = default;

size_t HalfEdgeEncoder::flipped_faces() const {
  return size_t(std::count(scratch_->flipped.begin(), scratch_->flipped.end(), uint8_t(1)));
}

bool HalfEdgeEncoder::prepare_walk(const QuantizedMesh& mesh) {
  detail::check_tokenizer_input(mesh);
  TraversalScratch& s = *scratch_;
  s.flipped.clear();
  if (mesh.face_count() == 0) return false;
  build_twins(mesh.faces, mesh.vertex_count(), policy_.twins, s.twin, s.twin_scratch);
  order_faces(policy_.face_order, mesh, s.twin.data(), s);
  return true;
}

size_t HalfEdgeEncoder::encode(const QuantizedMesh& mesh, Tokens& out) {
  out.clear();
  TokenSink sink(mesh, out);
  return walk(mesh, sink);
}

}  // namespace edgebench
