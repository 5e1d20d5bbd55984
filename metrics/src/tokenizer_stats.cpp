// Table 1 statistics: one encode pass for the figures and the round trip, then timed passes.
#include <chrono>
#include <cstdio>

#include "edgebench/metrics/tokenizer_stats.h"

namespace edgebench {
TokenizerStats measure_tokenizer(TokenizerKind kind, const Corpus& corpus, const StatsOptions& options) {
  TokenizerStats s;
  s.kind = kind;
  std::vector<QuantizedMesh> own_inputs;
  std::vector<const QuantizedMesh*> inputs;
  if (tokenizer_info(kind).fixed_bins != 0) {  // their own preparation, or the mesh at their bins
    for (const auto& m : corpus.meshes) own_inputs.push_back(tokenizer_input(kind, m.mesh));
    for (const auto& m : own_inputs) inputs.push_back(&m);
  } else {
    for (const auto& m : corpus.meshes) inputs.push_back(&m.mesh.quantized);
  }
  MeshEncoder encoder(kind);
  size_t exact = 0, oriented = 0, subsequences_total = 0;
  double ratio_sum = 0, tokens_per_face_sum = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const TokenizedMesh t = encoder.tokenize(*inputs[i]);
    if (t.faces == 0) continue;  // an own preparation (AMT's) can empty a mesh
    const SequenceStats q = sequence_stats(kind, t, *inputs[i]);
    ++s.meshes;
    s.faces_total += t.faces;
    s.tokens_total += t.tokens.size();
    subsequences_total += t.subsequences;
    ratio_sum += q.compression_ratio;
    tokens_per_face_sum += q.tokens_per_face;
    s.per_mesh_tokens_per_face.push_back(q.tokens_per_face);
    s.per_mesh_subsequences.push_back(double(t.subsequences));
    exact += q.roundtrip_exact;
    oriented += q.orientation_preserved.value_or(false);
    if (!q.roundtrip_exact) s.roundtrip_failures.push_back(corpus.meshes[i].path);
  }
  if (s.meshes == 0) return s;
  const double n = double(s.meshes);
  s.compression_ratio_mean = ratio_sum / n;
  s.compression_ratio_total = double(s.tokens_total) / (9.0 * double(s.faces_total));
  s.subsequences_mean = double(subsequences_total) / n;
  s.tokens_per_face_mean = tokens_per_face_sum / n;
  s.roundtrip_exact_rate = double(exact) / n;
  if (kind != TokenizerKind::Amt) s.orientation_preserved_rate = double(oriented) / n;

  using Clock = std::chrono::steady_clock;
  Tokens tokens;
  size_t passes = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  do {
    for (const QuantizedMesh* m : inputs) encoder.encode(*m, tokens);
    ++passes;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < options.min_timing_seconds);
  s.meshes_per_second = double(passes * inputs.size()) / elapsed;
  s.faces_per_second = double(passes) * double(s.faces_total) / elapsed;
  return s;
}

nlohmann::json tokenizer_stats_json(const TokenizerStats& s) {
  nlohmann::json j = {
      {"meshes", s.meshes},
      {"faces_total", s.faces_total},
      {"tokens_total", s.tokens_total},
      {"compression_ratio_mean", s.compression_ratio_mean},
      {"compression_ratio_total", s.compression_ratio_total},
      {"subsequences_mean", s.subsequences_mean},
      {"tokens_per_face_mean", s.tokens_per_face_mean},
      {"meshes_per_second", s.meshes_per_second},
      {"faces_per_second", s.faces_per_second},
      {"roundtrip_exact_rate", s.roundtrip_exact_rate},
      {"orientation_preserved_rate", nullptr},
      {"roundtrip_failures", s.roundtrip_failures},
  };
  if (s.orientation_preserved_rate) j["orientation_preserved_rate"] = *s.orientation_preserved_rate;
  return j;
}

std::string format_stats_table(const std::vector<TokenizerStats>& stats) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-18s %7s %9s %9s %9s %8s %8s %11s %12s %9s %9s\n", "tokenizer", "meshes",
                "faces", "ratio", "ratio_tot", "sub_seq", "tok/face", "meshes/s", "faces/s", "roundtrip",
                "oriented");
  out += line;
  for (const auto& s : stats) {
    char orient[32] = "-";
    if (s.orientation_preserved_rate) std::snprintf(orient, sizeof orient, "%.4f", *s.orientation_preserved_rate);
    std::snprintf(line, sizeof line, "%-18s %7zu %9zu %8.2f%% %8.2f%% %8.2f %8.3f %11.0f %12.0f %9.4f %9s\n",
                  std::string(tokenizer_name(s.kind)).c_str(), s.meshes, s.faces_total,
                  100 * s.compression_ratio_mean, 100 * s.compression_ratio_total, s.subsequences_mean,
                  s.tokens_per_face_mean, s.meshes_per_second, s.faces_per_second, s.roundtrip_exact_rate, orient);
    out += line;
  }
  return out;
}

}  // namespace edgebench
