// The grammar of BPT's and DeepMesh's sequences, and their decoder (SPEC-NOTES "BPT and
// DeepMesh"): exactly the sequences their encoder writes, token by token.
#include <array>
#include <string>

#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"
#include "grammar_validation.h"
#include "patch_code.h"
#include "vertex_merger.h"

namespace edgebench {

PatchGrammar::PatchGrammar(const PatchCode& code, bool expect_bos, FaceBounds bounds)
    : code_(code), expect_bos_(expect_bos), bounds_(bounds) {
  check_face_bounds(bounds);
  reset();
}

void PatchGrammar::reset() {
  state_ = expect_bos_ ? State::ExpectBos : State::Between;
  next_level_ = 0;
  in_patch_ = 0;
  faces_ = 0;
  patches_ = 0;
  opened_by_start_ = false;
  codes_ = previous_ = centre_ = {-1, -1, -1};
}

int PatchGrammar::level_of(int32_t token) const {
  const int32_t c = token - token::kCoord0;
  for (int l = 0; l <= code_.levels; ++l) {
    const int32_t base = detail::level_base(code_, l), s = code_.sizes[l == code_.levels ? 0 : l];
    if (c >= base && c < base + s * s * s) return l;
  }
  return -1;
}

int PatchGrammar::vocabulary_size() const { return token::kCoord0 + patch_code_vocabulary(code_); }

std::string PatchGrammar::level_text(int level) const {
  const int32_t base = token::kCoord0 + detail::level_base(code_, level), s = code_.sizes[level == code_.levels ? 0 : level];
  const std::string range = " (" + std::to_string(base) + ".." + std::to_string(base + s * s * s - 1) + ")";
  if (level == code_.levels) return "a patch start" + range;
  if (level == code_.levels - 1) return "an offset" + range;
  return (code_.levels == 3 && level == 0 ? "a patch id" : "a block") + range;
}

// A vertex completed by `code` at the last level: a face's corners must differ.
PatchGrammar::Verdict PatchGrammar::vertex_verdict(int32_t code) const {
  if (in_patch_ == 0) return Verdict::Allowed;  // a patch's centre may be any vertex
  std::array<int32_t, 3> v = codes_;
  v[size_t(code_.levels - 1)] = code;
  if (v == previous_) return Verdict::SameVertexTwice;
  if (v == centre_) return Verdict::CentreInWalk;
  return Verdict::Allowed;
}

PatchGrammar::Verdict PatchGrammar::verdict(int32_t token) const {
  if (state_ == State::Done) return token == token::kPad ? Verdict::Allowed : Verdict::AfterEos;
  if (state_ == State::ExpectBos) return token == token::kBos ? Verdict::Allowed : Verdict::NoBos;
  const int level = level_of(token);
  const int32_t code = token - token::kCoord0;
  if (state_ == State::InVertex) {  // the vertex's finer levels are due, each one
    if (level != next_level_) return Verdict::LevelDue;
    return level == code_.levels - 1 ? vertex_verdict(code) : Verdict::Allowed;
  }
  if (token == token::kEos) {
    if (in_patch_ < 3 && patches_ > 0) return Verdict::EosBeforeFace;
    return faces_ >= bounds_.min_faces ? Verdict::Allowed : Verdict::BelowMinFaces;
  }
  if (faces_ >= bounds_.max_faces) return Verdict::AtMaxFaces;
  if (level < 0) return Verdict::NotInVocabulary;
  if (patches_ == 0) return level == 0 ? Verdict::Allowed : Verdict::FirstLevelFirst;
  if (level == code_.levels) return in_patch_ >= 3 ? Verdict::Allowed : Verdict::StartBeforeFace;
  const bool forced = opened_by_start_ && in_patch_ == 1;  // the vertex after a patch's centre
  if (forced && level != 0) return Verdict::EveryLevelAfterStart;
  if (!forced && level < code_.levels - 1 && code == codes_[size_t(level)]) return Verdict::RepeatedLevel;
  return level == code_.levels - 1 ? vertex_verdict(code) : Verdict::Allowed;
}

std::string PatchGrammar::reject_reason(int32_t token) const {
  switch (verdict(token)) {
    case Verdict::Allowed: return "";
    case Verdict::AfterEos: return "only PAD may follow EOS";
    case Verdict::NoBos: return "the sequence must start with BOS";
    case Verdict::LevelDue: return "expected " + level_text(next_level_) + ", got token " + std::to_string(token);
    case Verdict::EosBeforeFace: return "EOS before the patch has a face (a centre and two more vertices)";
    case Verdict::NotInVocabulary:
      return "token " + std::to_string(token) + " is not in " + std::string(code_.name) + "'s vocabulary (" +
             std::to_string(token::kCoord0) + ".." + std::to_string(vocabulary_size() - 1) + ", EOS)";
    case Verdict::FirstLevelFirst: return "the sequence starts with " + level_text(0);
    case Verdict::StartBeforeFace: return "a patch start before the patch has a face";
    case Verdict::EveryLevelAfterStart: return "the vertex after a patch's centre writes every level, from " + level_text(0);
    case Verdict::RepeatedLevel: return "a level equal to the current one (the code leaves it out)";
    case Verdict::SameVertexTwice: return "the same vertex twice in a row (a face with two equal corners)";
    case Verdict::CentreInWalk: return "the patch's centre inside its own walk (a face with two equal corners)";
    case Verdict::BelowMinFaces: return "EOS before min_faces faces";
    case Verdict::AtMaxFaces: return "max_faces faces are complete: only EOS may follow";
  }
  return "";
}

bool PatchGrammar::step(int32_t token) {
  if (!is_allowed(token)) return false;
  if (state_ == State::ExpectBos) return state_ = State::Between, true;
  if (state_ == State::Done) return true;
  if (token == token::kEos) return state_ = State::Done, true;
  const int level = level_of(token);
  const int32_t code = token - token::kCoord0;
  if (level == code_.levels || patches_ == 0) {  // a new patch: its centre's first level
    ++patches_;
    in_patch_ = 0;
    opened_by_start_ = level == code_.levels;
    codes_ = {-1, -1, -1};
    codes_[0] = opened_by_start_ ? code - detail::level_base(code_, code_.levels) : code;
  } else {
    codes_[size_t(level)] = code;
  }
  const int set = level == code_.levels ? 0 : level;
  for (int l = set + 1; l < 3; ++l) codes_[size_t(l)] = l < code_.levels ? -1 : 0;
  if (set + 1 < code_.levels) {
    next_level_ = set + 1;
    state_ = State::InVertex;
    return true;
  }
  state_ = State::Between;
  if (in_patch_ == 0) centre_ = codes_;
  previous_ = codes_;
  if (++in_patch_ >= 3) ++faces_;
  return true;
}

void PatchGrammar::allowed_mask(std::span<uint8_t> mask) const {
  for (size_t t = 0; t < mask.size(); ++t) mask[t] = is_allowed(int32_t(t)) ? 1 : 0;
}

ValidationResult validate_patch_sequence(const PatchCode& code, std::span<const int32_t> tokens, bool require_bos_eos) {
  return detail::validate_with(
      PatchGrammar(code, detail::expects_bos(tokens, require_bos_eos)), tokens, require_bos_eos,
      [](const PatchGrammar& g) { return g.patches(); },
      [](const PatchGrammar& g) -> std::string {
        if (!g.at_boundary()) return "the sequence ends inside a vertex (truncated)";
        return g.patches() > 0 && g.vertices_in_patch() < 3 ? "the last patch has no face" : "";
      });
}

// serializaiton.deserialize on the sequences the grammar accepts: each patch decodes into the
// fan (centre, w_j, w_j+1). Stops at the first token the grammar refuses, keeping what decoded
// before it.
DecodeResult patch_decode(const PatchCode& code, std::span<const int32_t> tokens) {
  DecodeResult r;
  r.mesh.bins = code.bins;
  size_t i, end;
  if ((r.error = detail::sequence_body(tokens, i, end))) return r;
  PatchGrammar g(code, false);
  std::vector<uint32_t> patch;
  detail::with_vertex_merger(code.bins, tokens.size() / 2 + 8, [&](auto& merger) {
    auto close_patch = [&] {
      for (size_t j = 1; j + 1 < patch.size(); ++j) r.dropped_degenerate += !detail::add_face(r.mesh.faces, patch[0], patch[j], patch[j + 1]);
      patch.clear();
    };
    for (; i < end; ++i) {
      const size_t patches = g.patches();
      if (!g.step(tokens[i])) {  // one verdict a token; the reason only for the bad one
        r.error = DecodeError{i, g.reject_reason(tokens[i])};
        break;
      }
      if (g.patches() != patches) close_patch();
      if (!g.at_boundary()) continue;
      uint16_t q[3];
      detail::coordinates_of(code, g.codes(), q);
      patch.push_back(merger.index_of(q, r.mesh.coords));
    }
    close_patch();
  });
  r.subsequences = g.patches();
  if (!r.error && !g.at_boundary()) r.error = DecodeError{end, "the sequence ends inside a vertex (truncated)"};
  else if (!r.error && g.patches() > 0 && g.vertices_in_patch() < 3) r.error = DecodeError{end, "the last patch has no face"};
  return r;
}

}  // namespace edgebench
