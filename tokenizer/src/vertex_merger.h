// What every detokenizer shares: merging vertices by coordinates (open addressing, linear
// probing, no allocation per vertex), the sequence frame, and degenerate-face filtering.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "edgebench/tokenizer/tokenizer.h"

namespace edgebench::detail {

class VertexMerger {
 public:
  explicit VertexMerger(size_t expected_vertices) {
    size_t cap = 16;
    while (cap < expected_vertices * 2) cap <<= 1;
    slots_.assign(cap, Slot{});
  }

  // Index of the vertex at (x, y, z), appending it to `coords` when new.
  uint32_t index_of(const uint16_t c[3], std::vector<uint16_t>& coords) {
    if (count_ * 2 >= slots_.size()) grow();
    const uint64_t key = (uint64_t(c[0]) << 32 | uint64_t(c[1]) << 16 | c[2]) + 1;  // 0 = empty
    for (size_t i = hash(key);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i].key == key) return slots_[i].index;
      if (slots_[i].key == 0) {
        slots_[i] = Slot{key, uint32_t(coords.size() / 3)};
        coords.insert(coords.end(), c, c + 3);
        ++count_;
        return slots_[i].index;
      }
    }
  }

 private:
  struct Slot {
    uint64_t key = 0;
    uint32_t index = 0;
  };
  size_t hash(uint64_t key) const { return size_t((key * 0x9E3779B97F4A7C15ull) >> 20) & (slots_.size() - 1); }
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
inline bool add_face(std::vector<uint32_t>& faces, uint32_t a, uint32_t b, uint32_t c) {
  if (a == b || b == c || a == c) return false;
  faces.insert(faces.end(), {a, b, c});
  return true;
}

}  // namespace edgebench::detail
