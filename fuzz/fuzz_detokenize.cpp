// The detokenizers, the validator and the grammar on arbitrary int sequences.
#include <cstdint>
#include <cstring>
#include <vector>

#include "edgebench/tokenizer/grammar.h"
#include "edgebench/tokenizer/tokenizer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<int32_t> tokens(size / 2);
  for (size_t i = 0; i < tokens.size(); ++i) {  // mostly small ids, sometimes anything
    int16_t v;
    std::memcpy(&v, data + 2 * i, 2);
    tokens[i] = (v & 0x4000) ? int32_t(int64_t(v) * 65536) : (v & 0x3ff);
  }
  for (auto kind : edgebench::all_tokenizers()) {
    const edgebench::DecodeResult d = edgebench::detokenize(kind, tokens);
    if (d.error && d.error->index > tokens.size()) __builtin_trap();
  }
  edgebench::validate_sequence(tokens, 512, /*require_bos_eos=*/true);
  const auto v = edgebench::validate_sequence(tokens, 512, false);
  const auto d = edgebench::decode_edgerunner(tokens);  // lenient, like the lenient validator
  if (v.valid != d.ok() || (!v.valid && v.error_index != d.error->index)) __builtin_trap();  // one grammar for both
  edgebench::Grammar g;
  std::vector<uint8_t> mask(518);
  for (int32_t t : tokens) {
    g.allowed_mask(mask);
    const bool allowed = t >= 0 && t < 518 && mask[size_t(t)];
    if (g.step(t) != allowed) __builtin_trap();
    if (!allowed && g.reject_reason(t).empty()) __builtin_trap();
  }
  return 0;
}
