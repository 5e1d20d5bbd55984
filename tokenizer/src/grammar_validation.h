// validate_patch_sequence and validate_compact_sequence: a whole sequence through one of the
// grammars with the same interface (step, reject_reason, faces, finished, at_boundary).
#pragma once
#include <span>
#include <string>

#include "edgebench/tokenizer/grammar.h"

namespace edgebench::detail {

// One verdict a token (step; the reason is computed only for the refused one). `subsequences(g)`
// counts them; `ending(g)` names what is wrong with a sequence that stops where EOS is optional
// (empty: nothing).
template <class Grammar, class Subsequences, class Ending>
ValidationResult validate_with(Grammar g, std::span<const int32_t> tokens, bool require_bos_eos, Subsequences subsequences,
                               Ending ending) {
  ValidationResult v;
  for (size_t k = 0; k < tokens.size(); ++k)
    if (!g.step(tokens[k])) {
      v.error_index = k, v.reason = g.reject_reason(tokens[k]), v.faces = g.faces(), v.subsequences = subsequences(g);
      return v;
    }
  v.faces = g.faces(), v.subsequences = subsequences(g), v.error_index = tokens.size();
  if (!g.finished()) {
    v.reason = require_bos_eos ? "the sequence ends without EOS" : ending(g);
    if (!v.reason.empty()) return v;
  }
  v.valid = true;
  return v;
}

inline bool expects_bos(std::span<const int32_t> tokens, bool require_bos_eos) {
  return require_bos_eos || (!tokens.empty() && tokens[0] == token::kBos);
}

}  // namespace edgebench::detail
