// What every detokenizer shares: merging vertices by coordinates (open addressing, linear
// probing, no allocation per vertex), the sequence frame, and degenerate-face filtering.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::detail {

// Key: uint32_t packs 10 bits per coordinate (bins <= 1024, 8-byte slots: the common tables
// stay in L1), uint64_t 16 bits (any bins).
template <typename Key>
class VertexMerger {
 public:
  static constexpr int kShift = sizeof(Key) == 4 ? 10 : 16;
  static constexpr int kMaxBins = 1 << kShift;

  // Sized for a load of at most 1/8 when the estimate holds (growing keeps it below 1/2):
  // linear probes then stay about one slot long. Measured on the development corpus,
  // EdgeRunner decoding 20% faster than at 1/2 (docs/BENCHMARKS.md); 8 bytes a slot.
  explicit VertexMerger(size_t expected_vertices) {
    size_t cap = 16;
    while (cap < expected_vertices * 8) cap <<= 1;
    slots_.assign(cap, Slot{});
  }

  // Index of the vertex at (x, y, z), appending it to `coords` when new. The probe is inlined
  // into the decoders' loops; appending and growing are not.
  [[gnu::always_inline]] uint32_t index_of(const uint16_t c[3], std::vector<uint16_t>& coords) {
    const Key key = (Key(c[0]) << 2 * kShift | Key(c[1]) << kShift | Key(c[2])) + 1;  // 0 = empty
    const size_t mask = slots_.size() - 1;
    const Slot* slots = slots_.data();
    size_t i = hash(key);
    while (slots[i].key != key) {
      if (slots[i].key == 0) return insert(i, key, c, coords);
      i = (i + 1) & mask;
    }
    return slots[i].index;
  }

 private:
  struct Slot {
    Key key = 0;
    uint32_t index = 0;
  };
  size_t hash(Key key) const { return size_t((uint64_t(key) * 0x9E3779B97F4A7C15ull) >> 20) & (slots_.size() - 1); }
  [[gnu::noinline]] uint32_t insert(size_t i, Key key, const uint16_t c[3], std::vector<uint16_t>& coords) {
    const uint32_t index = uint32_t(coords.size() / 3);
    slots_[i] = Slot{key, index};
    coords.insert(coords.end(), c, c + 3);
    if (++count_ * 2 >= slots_.size()) grow();
    return index;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.size() * 2, Slot{});
    for (const Slot& s : old) {
      if (s.key == 0) continue;
      size_t i = hash(s.key);
      while (slots_[i].key != 0) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  size_t count_ = 0;
};

// Runs fn(merger) with the narrowest merger that holds `bins`.
template <typename Fn>
void with_vertex_merger(int bins, size_t expected_vertices, Fn&& fn) {
  if (bins <= VertexMerger<uint32_t>::kMaxBins) {
    VertexMerger<uint32_t> merger(expected_vertices);
    fn(merger);
  } else {
    VertexMerger<uint64_t> merger(expected_vertices);
    fn(merger);
  }
}

// The part of a sequence the AMT and naive decoders read: a leading BOS is skipped, the body
// ends at the first EOS, after which only PAD may follow. Returns the error for anything else.
inline std::optional<DecodeError> sequence_body(std::span<const int32_t> t, size_t& begin, size_t& end) {
  begin = !t.empty() && t[0] == token::kBos ? 1 : 0;
  end = begin;
  while (end < t.size() && t[end] != token::kEos) ++end;
  for (size_t j = end + 1; j < t.size(); ++j)
    if (t[j] != token::kPad) return DecodeError{j, "only PAD may follow EOS"};
  return std::nullopt;
}

// Appends face (a, b, c) unless two of its corners are the same vertex; returns whether it did.
[[gnu::always_inline]] inline bool add_face(std::vector<uint32_t>& faces, uint32_t a, uint32_t b, uint32_t c) {
  if (a == b || b == c || a == c) return false;
  faces.push_back(a);
  faces.push_back(b);
  faces.push_back(c);
  return true;
}

}  // namespace edgebench::detail
