// edgebench tokenize --tokenizer NAME [--bins 512] MESH --out FILE
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tokenizer_options.h"
#include "edgebench/load/load.h"
#include "edgebench/tokenizer/token_file.h"

namespace edgebench::cli {

void add_tokenize(CLI::App& app) {
  struct Args {
    std::string tokenizer = "edgerunner", mesh, out, orient = "keep";
    int bins = token::kDefaultBins;
    double bound = 0.95;
    bool raw = false, bos_eos = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("tokenize", "Tokenize one mesh file (loaded, cleaned, normalized, quantized as SPEC 1)");
  cmd->add_option("--tokenizer", args->tokenizer, tokenizer_option_help("edgerunner"));
  cmd->add_option("--bins", args->bins, "quantization bins (amt always uses its own 128)")->capture_default_str()->check(CLI::Range(2, token::kMaxBins));
  cmd->add_option("--bound", args->bound, "normalization bound")->capture_default_str();
  cmd->add_option("mesh", args->mesh, "input mesh (any format assimp reads)")->required();
  cmd->add_option("--out", args->out, "output .json (tokens + statistics) or .npy (int16)")->required();
  cmd->add_flag("--raw", args->raw, "write the public code's raw ids (meto: id - 3; AMT: 0..127, separator 128; BPT, DeepMesh: id - 6)");
  cmd->add_flag("--bos-eos", args->bos_eos, "wrap the sequence in BOS ... EOS");
  cmd->add_option("--orient", args->orient, "face orientation before tokenizing: keep, consistent or outward (docs/PREP.md)")
      ->check([](const std::string& mode) {
        return parse_orient_mode(mode) ? std::string() : "must be one of " + std::string(kOrientModes);
      })->capture_default_str();
  cmd->callback([args] {
    auto kind = parse_tokenizer_name(args->tokenizer);
    if (!kind) throw CLI::ValidationError("--tokenizer", unknown_tokenizer_message(args->tokenizer));
    if (args->raw && tokenizer_info(*kind).raw_ids == "none") throw CLI::ValidationError("--raw", no_raw_ids_message(*kind));
    PreparedMesh prepared = prepare_mesh(isolated_loader().load(args->mesh, {.keep_attributes = false}),
                                         {args->bound, args->bins, *parse_orient_mode(args->orient)});
    const QuantizedMesh input = tokenizer_input(*kind, prepared);
    if (input.face_count() == count_zero_area_faces(input))  // never an empty token file that looks like a result
      throw MeshError(args->mesh + ": no face with area left after cleaning and quantization: nothing to tokenize");
    TokenizedMesh t = encode_mesh(*kind, input);
    const SequenceStats q = sequence_stats(*kind, t, input);
    nlohmann::json stats = {
        {"source", args->mesh},
        {"faces", t.faces},
        {"vertices", t.vertices},
        {"tokens", t.tokens.size()},
        {"subsequences", t.subsequences},
        {"flipped_faces", t.flipped_faces},
        {"orient", args->orient},
        {"flipped_by_orient", prepared.flipped_by_orient},
        {"flipped_after_quantization", prepared.flipped_after_quantization},
        {"compression_ratio", q.compression_ratio},
        {"tokens_per_face", q.tokens_per_face},
        {"roundtrip_exact", q.roundtrip_exact},
        {"collapsed_by_quantization", prepared.requantize.degenerate_faces + prepared.requantize.duplicate_faces},
    };
    TokenFile file{*kind, t.bins, std::move(t.tokens), {}};
    file.stats_json = stats.dump();
    if (args->bos_eos) {
      file.tokens.insert(file.tokens.begin(), token::kBos);
      file.tokens.push_back(token::kEos);
    }
    write_token_file(args->out, file, args->raw);
  });
}

}  // namespace edgebench::cli
