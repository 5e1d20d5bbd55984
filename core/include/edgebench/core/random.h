// Deterministic random numbers: the same seed gives the same stream on every platform and
// standard library (std:: distributions are implementation-defined, so we avoid them).
#pragma once
#include <cstdint>
#include <string_view>

namespace edgebench {

// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, statistically good enough for sampling.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  uint64_t below(uint64_t n) { return n ? next() % n : 0; }  // bias < n / 2^64

 private:
  uint64_t state_;
};

// 64-bit FNV-1a, for seeds and content hashes.
inline uint64_t fnv1a(std::string_view bytes, uint64_t h = 0xCBF29CE484222325ull) {
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

// The seed of one draw: a pure function of (global seed, uid, variant, purpose).
inline uint64_t derive_seed(uint64_t seed, std::string_view uid, uint64_t variant, std::string_view purpose) {
  uint64_t h = fnv1a(uid, fnv1a(std::string_view(reinterpret_cast<const char*>(&seed), sizeof seed)));
  h = fnv1a(std::string_view(reinterpret_cast<const char*>(&variant), sizeof variant), h);
  return Random(fnv1a(purpose, h)).next();
}

}  // namespace edgebench
