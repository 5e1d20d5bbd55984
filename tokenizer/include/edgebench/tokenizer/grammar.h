// EdgeRunner's decoding grammar as a state machine (SPEC 2):
//   BOS (B c c c c c c c c c ((N|P) c c c)*)* EOS PAD*
// Feed tokens one by one; ask which tokens may come next (the 518-entry mask a constrained
// sampler needs). Every call is O(1) except allowed_mask, which is O(vocabulary).
// FaceBounds make it a sampling constraint: EOS is masked until min_faces faces are complete,
// and once max_faces are, EOS is the only token left.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "edgebench/tokenizer/vocabulary.h"

namespace edgebench {

struct FaceBounds {
  size_t min_faces = 0;
  size_t max_faces = SIZE_MAX;
};
// Throws std::invalid_argument when min_faces > max_faces.
void check_face_bounds(const FaceBounds& bounds);

class Grammar {
 public:
  // Throws as check_face_bounds does.
  explicit Grammar(int bins = token::kDefaultBins, bool expect_bos = true, FaceBounds bounds = {});

  void reset();
  bool is_allowed(int32_t token) const;
  // Advances when the token is allowed; otherwise returns false and keeps the state.
  bool step(int32_t token);
  // Why `token` is not allowed here (empty when it is).
  std::string reject_reason(int32_t token) const;
  // mask[t] = 1 when token t may come next; mask.size() must be vocabulary_size().
  void allowed_mask(std::span<uint8_t> mask) const;

  // True at a token boundary after at least BOS: the sequence may end with EOS (or, for a
  // sequence without BOS/EOS, simply stop) here.
  bool at_boundary() const { return state_ == State::Between; }
  bool finished() const { return state_ == State::Done; }
  bool in_subsequence() const { return in_subsequence_; }
  size_t faces() const { return faces_; }  // complete faces so far
  int vocabulary_size() const { return token::kCoord0 + bins_; }

 private:
  enum class State : uint8_t { ExpectBos, Between, Coordinates, Done };
  int bins_;
  bool expect_bos_;
  FaceBounds bounds_;
  State state_;
  size_t faces_ = 0;
  uint8_t remaining_ = 0;  // coordinates still expected
  bool in_subsequence_ = false;
};

struct ValidationResult {
  bool valid = false;
  size_t error_index = 0;  // first bad token (== size for a truncated sequence)
  std::string reason;
  size_t faces = 0;
  size_t subsequences = 0;
};

// `require_bos_eos`: the strict model form (BOS ... EOS). Otherwise BOS/EOS are optional.
ValidationResult validate_sequence(std::span<const int32_t> tokens, int bins = token::kDefaultBins,
                                   bool require_bos_eos = false);

}  // namespace edgebench
