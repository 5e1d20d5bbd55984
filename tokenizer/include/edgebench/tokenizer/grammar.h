// EdgeRunner's decoding grammar as a state machine (SPEC 2):
//   BOS (B c c c c c c c c c ((N|P) c c c)*)* EOS PAD*
// Feed tokens one by one; ask which tokens may come next (the 518-entry mask a constrained
// sampler needs). Every call is O(1) except allowed_mask, which is O(vocabulary).
// FaceBounds make it a sampling constraint: EOS is masked until min_faces faces are complete,
// and once max_faces are, EOS is the only token left.
#pragma once
#include <cstddef>
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "edgebench/tokenizer/tokenizer.h"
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

// The grammar of a BPT or DeepMesh sequence (SPEC-NOTES "BPT and DeepMesh"), as a state
// machine over model ids (code + 6): exactly what their encoder writes. A sequence is patches;
// the first starts with its centre's codes unshifted, every later one with the centre's first
// level in the patch-start range; the vertex after a patch start writes every level; elsewhere
// a vertex writes its codes from the first level that changes (a coarser level is followed by
// every finer one); no face gets two equal corners; a patch ends after at least one face. EOS
// at a patch end. Every call is O(1) except allowed_mask, O(vocabulary) (4,678 or 5,126 ids).
class PatchGrammar {
 public:
  // FaceBounds as Grammar's: EOS masked below min_faces faces, only EOS once max_faces are.
  explicit PatchGrammar(const PatchCode& code, bool expect_bos = true, FaceBounds bounds = {});
  void reset();
  bool is_allowed(int32_t token) const { return verdict(token) == Verdict::Allowed; }
  bool step(int32_t token);  // advances when allowed, else returns false and keeps the state
  std::string reject_reason(int32_t token) const;  // empty when allowed
  void allowed_mask(std::span<uint8_t> mask) const;  // mask.size() == vocabulary_size()
  int vocabulary_size() const;
  bool at_boundary() const { return state_ == State::Between; }  // after a whole vertex (or at the start)
  bool finished() const { return state_ == State::Done; }
  size_t faces() const { return faces_; }
  size_t patches() const { return patches_; }
  size_t vertices_in_patch() const { return in_patch_; }
  const std::array<int32_t, 3>& codes() const { return codes_; }  // the last vertex's codes by level

 private:
  enum class State : uint8_t { ExpectBos, Between, InVertex, Done };
  enum class Verdict : uint8_t {
    Allowed, AfterEos, NoBos, LevelDue, EosBeforeFace, NotInVocabulary, FirstLevelFirst, StartBeforeFace,
    EveryLevelAfterStart, RepeatedLevel, SameVertexTwice, CentreInWalk, BelowMinFaces, AtMaxFaces
  };
  Verdict verdict(int32_t token) const;  // reject_reason's decision without its text
  Verdict vertex_verdict(int32_t last_code) const;
  int level_of(int32_t token) const;  // 0..levels-1, levels for a patch start, -1 outside
  std::string level_text(int level) const;
  const PatchCode& code_;
  bool expect_bos_;
  FaceBounds bounds_;
  State state_ = State::Between;
  int next_level_ = 0;
  size_t in_patch_ = 0, faces_ = 0, patches_ = 0;
  bool opened_by_start_ = false;  // the current patch began with a patch-start id
  std::array<int32_t, 3> codes_{}, previous_{}, centre_{};
};

// edgerunner-compact's grammar (SPEC-NOTES "edgerunner-compact") over model ids: sub-sequences
// S b o ((B b)? o){2} then steps, each a residual id, a step-offset id, or a step-block id and
// an offset; EOS between faces. It keeps the decoder's state (the current face, the current
// block), so it refuses a vertex not written in its cheapest form, a face with two equal
// corners and a residual leaving the bins: exactly the sequences the encoder writes. Every
// token it allows has an allowed continuation (no dead ends for a sampler). O(1) a token;
// allowed_mask O(vocabulary) (22,534 ids).
class CompactGrammar {
 public:
  // FaceBounds as Grammar's: EOS masked below min_faces faces, only EOS once max_faces are.
  explicit CompactGrammar(bool expect_bos = true, FaceBounds bounds = {});
  void reset();
  bool is_allowed(int32_t token) const { return verdict(token) == Verdict::Allowed; }
  bool step(int32_t token);  // advances when allowed, else returns false and keeps the state
  std::string reject_reason(int32_t token) const;  // empty when allowed
  void allowed_mask(std::span<uint8_t> mask) const;
  int vocabulary_size() const;
  bool at_boundary() const { return state_ == State::Between && first_face_ == 0; }
  bool finished() const { return state_ == State::Done; }
  size_t faces() const { return faces_; }
  size_t subsequences() const { return subsequences_; }
  // After a step that completed a face: true, and its corners (bins) in decoded winding.
  bool face_ready() const { return face_ready_; }
  const std::array<std::array<int32_t, 3>, 3>& last_face() const { return last_face_; }

 private:
  enum class State : uint8_t { ExpectBos, Between, OffsetDue, Done };
  enum class Form : uint8_t { Residual, Offset, Block };
  enum class Verdict : uint8_t {
    Allowed, AfterEos, NoBos, OffsetDue, EosInFirstFace, NotInVocabulary, SameBlock, FirstFaceVertexDue, RepeatsCorner,
    StartFirst, StepDue, OutsideBins, RepeatsGateCorner, ResidualReaches, BelowMinFaces, AtMaxFaces, BlockInsideResidual
  };
  Verdict verdict(int32_t token) const;  // reject_reason's decision without its text
  Verdict step_vertex_verdict(int control, const std::array<int32_t, 3>& w, Form form) const;
  bool expect_bos_;
  FaceBounds bounds_;
  State state_ = State::Between;
  bool in_subsequence_ = false, face_ready_ = false;
  int first_face_ = 0;  // vertices of a sub-sequence's first face read so far (0 once it is whole)
  int control_ = -1;    // the pending step's control (0 N, 1 P) while its offset is due
  int32_t pending_block_ = -1, block_ = -1;
  size_t faces_ = 0, subsequences_ = 0;
  std::array<std::array<int32_t, 3>, 3> corners_{}, last_face_{};  // the current face (v0, v1, v2)
};
ValidationResult validate_compact_sequence(std::span<const int32_t> tokens, bool require_bos_eos = false);

// validate_sequence for BPT and DeepMesh: the grammar above over a whole sequence.
ValidationResult validate_patch_sequence(const PatchCode& code, std::span<const int32_t> tokens, bool require_bos_eos = false);

}  // namespace edgebench
