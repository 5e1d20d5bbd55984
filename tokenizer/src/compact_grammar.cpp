// edgerunner-compact's grammar and decoder (SPEC-NOTES "edgerunner-compact"). The grammar
// keeps the decoder's state (the current face's corners and block), so it accepts exactly the
// canonical sequences the encoder writes: every vertex in the cheapest of its three forms, no
// face with two equal corners, every coordinate inside the 128 bins.
#include "compact_code.h"
#include "edgebench/tokenizer/grammar.h"
#include "grammar_validation.h"
#include "vertex_merger.h"

namespace edgebench {

using namespace detail::compact;

CompactGrammar::CompactGrammar(bool expect_bos, FaceBounds bounds) : expect_bos_(expect_bos), bounds_(bounds) {
  check_face_bounds(bounds);
  reset();
}

void CompactGrammar::reset() {
  state_ = expect_bos_ ? State::ExpectBos : State::Between;
  in_subsequence_ = false;
  first_face_ = 0;
  control_ = -1;
  pending_block_ = block_ = -1;
  faces_ = subsequences_ = 0;
}

int CompactGrammar::vocabulary_size() const { return kVocabularySize; }

namespace {

enum class Kind { Start, Block, Offset, Residual, StepOffset, StepBlock, Other };

Kind kind_of(int32_t t, int& control, int32_t& value) {
  control = 0;
  if (t >= kStart && t < kBlock) return value = t - kStart, Kind::Start;
  if (t >= kBlock && t < kOffset) return value = t - kBlock, Kind::Block;
  if (t >= kOffset && t < kResidual) return value = t - kOffset, Kind::Offset;
  if (t >= kResidual && t < kStepOffset) return control = (t - kResidual) / kCells, value = (t - kResidual) % kCells, Kind::Residual;
  if (t >= kStepOffset && t < kStepBlock) return control = (t - kStepOffset) / kCells, value = (t - kStepOffset) % kCells, Kind::StepOffset;
  if (t >= kStepBlock && t < kVocabularySize) return control = (t - kStepBlock) / kBlocks, value = (t - kStepBlock) % kBlocks, Kind::StepBlock;
  return value = 0, Kind::Other;
}

bool inside(const Vertex& v) {
  for (int32_t c : v)
    if (c < 0 || c >= kBins) return false;
  return true;
}

}  // namespace

// A step's new vertex w, written in `form`: inside the bins, its face without two equal
// corners, and the cheapest form that reaches it.
CompactGrammar::Verdict CompactGrammar::step_vertex_verdict(int control, const std::array<int32_t, 3>& w, Form form) const {
  const Face face{corners_[0], corners_[1], corners_[2]};
  if (!inside(w)) return Verdict::OutsideBins;
  if (face.on_gate(control, w)) return Verdict::RepeatsGateCorner;
  if (form != Form::Residual && residual_of(w, face.predicted(control)) >= 0) return Verdict::ResidualReaches;
  return Verdict::Allowed;
}

CompactGrammar::Verdict CompactGrammar::verdict(int32_t t) const {
  if (state_ == State::Done) return t == token::kPad ? Verdict::Allowed : Verdict::AfterEos;
  if (state_ == State::ExpectBos) return t == token::kBos ? Verdict::Allowed : Verdict::NoBos;
  int control;
  int32_t value;
  const Kind kind = kind_of(t, control, value);
  auto repeats_first_face_corner = [&](const Vertex& w) {
    for (int k = 0; k < first_face_; ++k)
      if (corners_[size_t(k)] == w) return true;
    return false;
  };
  if (state_ == State::OffsetDue) {  // after a block: the vertex's offset
    if (kind != Kind::Offset) return Verdict::OffsetDue;
    const Vertex w = vertex_at(pending_block_, value);
    if (first_face_ == 0 && control_ >= 0) return step_vertex_verdict(control_, w, Form::Block);
    return repeats_first_face_corner(w) ? Verdict::RepeatsCorner : Verdict::Allowed;
  }
  if (t == token::kEos) {
    if (first_face_ != 0) return Verdict::EosInFirstFace;
    return faces_ >= bounds_.min_faces ? Verdict::Allowed : Verdict::BelowMinFaces;
  }
  if (first_face_ == 0 && faces_ >= bounds_.max_faces) return Verdict::AtMaxFaces;
  if (kind == Kind::Other) return Verdict::NotInVocabulary;
  if (first_face_ > 0) {  // the first face's second or third vertex: block? offset
    if (kind == Kind::Block) return value == block_ ? Verdict::SameBlock : Verdict::Allowed;
    if (kind != Kind::Offset) return Verdict::FirstFaceVertexDue;
    return repeats_first_face_corner(vertex_at(block_, value)) ? Verdict::RepeatsCorner : Verdict::Allowed;
  }
  if (kind == Kind::Start) return Verdict::Allowed;
  if (!in_subsequence_) return Verdict::StartFirst;
  switch (kind) {
    case Kind::Residual: {
      const Face face{corners_[0], corners_[1], corners_[2]};
      return step_vertex_verdict(control, apply_residual(face.predicted(control), value), Form::Residual);
    }
    case Kind::StepOffset: return step_vertex_verdict(control, vertex_at(block_, value), Form::Offset);
    case Kind::StepBlock: {
      if (value == block_) return Verdict::SameBlock;
      // A block the residual box covers whole would leave its offset no canonical value: every
      // vertex in it is one residual token. (Anything less leaves a slab of 256 cells, more
      // than the two gate corners a face must avoid.)
      const Vertex corner = vertex_at(value, 0), predicted = Face{corners_[0], corners_[1], corners_[2]}.predicted(control);
      bool covered = true;
      for (int a = 0; a < 3; ++a) covered &= predicted[size_t(a)] + kResidualMin == corner[size_t(a)];
      return covered ? Verdict::BlockInsideResidual : Verdict::Allowed;
    }
    default: return Verdict::StepDue;
  }
}

std::string CompactGrammar::reject_reason(int32_t t) const {
  switch (verdict(t)) {
    case Verdict::Allowed: return "";
    case Verdict::AfterEos: return "only PAD may follow EOS";
    case Verdict::NoBos: return "the sequence must start with BOS";
    case Verdict::OffsetDue: return "expected an offset (" + std::to_string(kOffset) + ".." + std::to_string(kResidual - 1) + ")";
    case Verdict::EosInFirstFace: return "EOS inside a sub-sequence's first face";
    case Verdict::NotInVocabulary:
      return "token " + std::to_string(t) + " is not in edgerunner-compact's vocabulary (6.." + std::to_string(kVocabularySize - 1) + ")";
    case Verdict::SameBlock: return "a new block equal to the current one";
    case Verdict::FirstFaceVertexDue: return "expected the first face's next vertex (a block or an offset)";
    case Verdict::RepeatsCorner: return "a face with two equal corners";
    case Verdict::StartFirst:
      return "a sequence starts with a sub-sequence start (" + std::to_string(kStart) + ".." + std::to_string(kBlock - 1) + ")";
    case Verdict::StepDue: return "expected a step (N or P fused with a residual, an offset or a block), a sub-sequence start or EOS";
    case Verdict::OutsideBins: return "a residual that leaves the 128 bins";
    case Verdict::RepeatsGateCorner: return "a face with two equal corners (the new vertex repeats a gate corner)";
    case Verdict::ResidualReaches:
      return "a vertex the parallelogram residual reaches, written in full (the code writes it as one residual token)";
    case Verdict::BelowMinFaces: return "EOS before min_faces faces";
    case Verdict::AtMaxFaces: return "max_faces faces are complete: only EOS may follow";
    case Verdict::BlockInsideResidual: return "a new block the residual covers whole (each of its vertices is one residual token)";
  }
  return "";
}

bool CompactGrammar::step(int32_t t) {
  if (!is_allowed(t)) return false;
  if (state_ == State::ExpectBos) return state_ = State::Between, true;
  if (state_ == State::Done) return true;
  if (t == token::kEos) return state_ = State::Done, true;
  int control;
  int32_t value;
  const Kind kind = kind_of(t, control, value);
  Face face{corners_[0], corners_[1], corners_[2]};
  auto first_face_vertex = [&](const Vertex& w) {
    corners_[size_t(first_face_)] = w;
    block_ = block_of(w);
    if (++first_face_ == 3) {
      first_face_ = 0;
      last_face_ = {corners_[0], corners_[1], corners_[2]};
      ++faces_;
      face_ready_ = true;
    }
  };
  auto step_vertex = [&](int c, const Vertex& w) {
    last_face_ = c == 0 ? std::array<Vertex, 3>{w, face.v0, face.v2} : std::array<Vertex, 3>{w, face.v1, face.v0};
    face.advance(c, w);
    corners_ = {face.v0, face.v1, face.v2};
    block_ = block_of(w);
    ++faces_;
    face_ready_ = true;
    control_ = -1;
  };
  face_ready_ = false;
  switch (kind) {
    case Kind::Start:
      ++subsequences_;
      in_subsequence_ = true;
      first_face_ = 0;
      control_ = -1;
      pending_block_ = value;
      state_ = State::OffsetDue;
      break;
    case Kind::Block:
      pending_block_ = value;
      state_ = State::OffsetDue;
      break;
    case Kind::Offset:
      if (state_ == State::OffsetDue) {
        state_ = State::Between;
        if (control_ >= 0) step_vertex(control_, vertex_at(pending_block_, value));
        else first_face_vertex(vertex_at(pending_block_, value));
      } else {
        first_face_vertex(vertex_at(block_, value));
      }
      break;
    case Kind::Residual: step_vertex(control, apply_residual(face.predicted(control), value)); break;
    case Kind::StepOffset: step_vertex(control, vertex_at(block_, value)); break;
    case Kind::StepBlock:
      control_ = control;
      pending_block_ = value;
      state_ = State::OffsetDue;
      break;
    case Kind::Other: break;
  }
  return true;
}

void CompactGrammar::allowed_mask(std::span<uint8_t> mask) const {
  for (size_t t = 0; t < mask.size(); ++t) mask[t] = is_allowed(int32_t(t)) ? 1 : 0;
}

ValidationResult validate_compact_sequence(std::span<const int32_t> tokens, bool require_bos_eos) {
  return detail::validate_with(
      CompactGrammar(detail::expects_bos(tokens, require_bos_eos)), tokens, require_bos_eos,
      [](const CompactGrammar& g) { return g.subsequences(); },
      [](const CompactGrammar& g) -> std::string {
        return g.at_boundary() ? "" : "the sequence ends inside a vertex or a first face (truncated)";
      });
}

DecodeResult compact_decode(std::span<const int32_t> tokens) {
  DecodeResult r;
  r.mesh.bins = kBins;
  size_t i, end;
  if ((r.error = detail::sequence_body(tokens, i, end))) return r;
  CompactGrammar g(false);
  detail::with_vertex_merger(kBins, tokens.size() / 2 + 8, [&](auto& merger) {
    for (; i < end; ++i) {
      if (!g.step(tokens[i])) {  // one verdict a token; the reason only for the bad one
        r.error = DecodeError{i, g.reject_reason(tokens[i])};
        return;
      }
      if (!g.face_ready()) continue;
      uint32_t corner[3];
      for (int k = 0; k < 3; ++k) {
        const uint16_t q[3] = {uint16_t(g.last_face()[size_t(k)][0]), uint16_t(g.last_face()[size_t(k)][1]), uint16_t(g.last_face()[size_t(k)][2])};
        corner[k] = merger.index_of(q, r.mesh.coords);
      }
      r.dropped_degenerate += !detail::add_face(r.mesh.faces, corner[0], corner[1], corner[2]);
    }
  });
  r.subsequences = g.subsequences();
  if (!r.error && !g.at_boundary()) r.error = DecodeError{end, "the sequence ends inside a vertex or a first face (truncated)"};
  return r;
}

}  // namespace edgebench
