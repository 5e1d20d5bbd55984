// The EdgeRunner sequence grammar; the detokenizer runs on it, so both reject the same tokens.
#include "edgebench/tokenizer/grammar.h"

#include <algorithm>
#include <stdexcept>

namespace edgebench {
namespace {

std::string describe(int32_t t, int bins) {
  switch (t) {
    case token::kPad: return "PAD";
    case token::kBos: return "BOS";
    case token::kEos: return "EOS";
    case token::kN: return "N";
    case token::kP: return "P";
    case token::kB: return "B";
  }
  if (token::is_coordinate(t, bins)) return "coordinate " + std::to_string(t - token::kCoord0);
  return "id " + std::to_string(t);
}

}  // namespace

void check_face_bounds(const FaceBounds& bounds) {
  if (bounds.min_faces > bounds.max_faces)
    throw std::invalid_argument("min_faces (" + std::to_string(bounds.min_faces) + ") is above max_faces (" +
                                std::to_string(bounds.max_faces) + ")");
}

Grammar::Grammar(int bins, bool expect_bos, FaceBounds bounds) : bins_(bins), expect_bos_(expect_bos), bounds_(bounds) {
  check_face_bounds(bounds);
  reset();
}

void Grammar::reset() {
  state_ = expect_bos_ ? State::ExpectBos : State::Between;
  remaining_ = 0;
  in_subsequence_ = false;
  faces_ = 0;
}

bool Grammar::is_allowed(int32_t t) const {
  switch (state_) {
    case State::ExpectBos: return t == token::kBos;
    case State::Between:
      if (t == token::kEos) return faces_ >= bounds_.min_faces;
      if (faces_ >= bounds_.max_faces) return false;
      return t == token::kB || (in_subsequence_ && (t == token::kN || t == token::kP));
    case State::Coordinates: return token::is_coordinate(t, bins_);
    case State::Done: return t == token::kPad;
  }
  return false;
}

bool Grammar::step(int32_t t) {
  if (!is_allowed(t)) return false;
  switch (state_) {
    case State::ExpectBos: state_ = State::Between; break;
    case State::Between:
      if (t == token::kEos) {
        state_ = State::Done;
      } else {
        remaining_ = t == token::kB ? 9 : 3;
        in_subsequence_ = true;
        state_ = State::Coordinates;
      }
      break;
    case State::Coordinates:
      if (--remaining_ == 0) {
        state_ = State::Between;
        ++faces_;
      }
      break;
    case State::Done: break;
  }
  return true;
}

std::string Grammar::reject_reason(int32_t t) const {
  if (is_allowed(t)) return {};
  if (t < 0 || t >= vocabulary_size())
    return "token " + std::to_string(t) + " out of range 0.." + std::to_string(vocabulary_size() - 1);
  const std::string got = ", got " + describe(t, bins_);
  switch (state_) {
    case State::ExpectBos: return "expected BOS" + got;
    case State::Between:
      if (t == token::kEos && faces_ < bounds_.min_faces)
        return "EOS before min_faces: " + std::to_string(faces_) + " of at least " + std::to_string(bounds_.min_faces) + " faces";
      if ((t == token::kB || t == token::kN || t == token::kP) && faces_ >= bounds_.max_faces)
        return "max_faces (" + std::to_string(bounds_.max_faces) + ") reached: only EOS may follow" + got;
      if (!in_subsequence_ && (t == token::kN || t == token::kP))
        return describe(t, bins_) + " before any B: a sequence must start a sub-sequence first";
      return std::string(in_subsequence_ ? "expected N, P, B or EOS" : "expected B or EOS") + got;
    case State::Coordinates:
      return "expected a coordinate (" + std::to_string(remaining_) + " more for this vertex group)" + got;
    case State::Done: return "only PAD may follow EOS" + got;
  }
  return "not allowed";
}

void Grammar::allowed_mask(std::span<uint8_t> mask) const {
  std::fill(mask.begin(), mask.end(), uint8_t(0));
  const int n = std::min<int>(int(mask.size()), vocabulary_size());
  if (state_ == State::Coordinates) {
    std::fill(mask.begin() + token::kCoord0, mask.begin() + n, uint8_t(1));
    return;
  }
  for (int t = 0; t < std::min(n, int(token::kCoord0)); ++t) mask[t] = is_allowed(t) ? 1 : 0;
}

ValidationResult validate_sequence(std::span<const int32_t> tokens, int bins, bool require_bos_eos) {
  ValidationResult r;
  size_t start = 0;
  if (!require_bos_eos && !tokens.empty() && tokens[0] == token::kBos) start = 1;
  Grammar g(bins, require_bos_eos);
  for (size_t i = start; i < tokens.size(); ++i) {
    const int32_t t = tokens[i];
    if (!g.step(t)) {
      r.error_index = i;
      r.reason = g.reject_reason(t);
      return r;
    }
    if (t == token::kB) ++r.subsequences;
    if (t == token::kB || t == token::kN || t == token::kP) ++r.faces;
  }
  if (g.finished() || (g.at_boundary() && !require_bos_eos)) {
    r.valid = true;
    return r;
  }
  r.error_index = tokens.size();
  if (g.at_boundary()) r.reason = "missing EOS";
  else if (tokens.empty()) r.reason = "empty sequence: expected BOS";
  else r.reason = "sequence ends inside a vertex group (truncated)";
  return r;
}

}  // namespace edgebench
