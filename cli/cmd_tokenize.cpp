// edgebench tokenize --tokenizer NAME [--bins 512] MESH --out FILE
#include <nlohmann/json.hpp>

#include "commands.h"
#include "edgebench/core/load.h"
#include "edgebench/tokenizer/token_file.h"

namespace edgebench::cli {

void add_tokenize(CLI::App& app) {
  struct Args {
    std::string tokenizer = "edgerunner", mesh, out;
    int bins = token::kDefaultBins;
    double bound = 0.95;
    bool raw = false, bos_eos = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("tokenize", "Tokenize one mesh file (loaded, cleaned, normalized, quantized as SPEC 1)");
  cmd->add_option("--tokenizer", args->tokenizer, "edgerunner, meto, amt or naive")->capture_default_str();
  cmd->add_option("--bins", args->bins, "quantization bins (edgerunner, meto, naive)")->capture_default_str()->check(CLI::Range(2, token::kMaxBins));
  cmd->add_option("--bound", args->bound, "normalization bound")->capture_default_str();
  cmd->add_option("mesh", args->mesh, "input mesh (any format assimp reads)")->required();
  cmd->add_option("--out", args->out, "output .json (tokens + statistics) or .npy (int16)")->required();
  cmd->add_flag("--raw", args->raw, "write the public code's raw ids (meto: id - 3; AMT: 0..127, separator 128)");
  cmd->add_flag("--bos-eos", args->bos_eos, "wrap the sequence in BOS ... EOS");
  cmd->callback([args] {
    auto kind = parse_tokenizer_name(args->tokenizer);
    if (!kind) throw CLI::ValidationError("--tokenizer", "unknown tokenizer '" + args->tokenizer + "'");
    PreparedMesh prepared = prepare_mesh(isolated_loader().load(args->mesh, {.keep_attributes = false}), {args->bound, args->bins});
    TokenizedMesh t = tokenize(*kind, prepared);
    TokenFile file{*kind, *kind == TokenizerKind::Amt ? kAmtBins : args->bins, std::move(t.tokens), {}};
    nlohmann::json stats = {
        {"source", args->mesh},
        {"faces", t.faces},
        {"vertices", tokenizer_input(*kind, prepared).vertex_count()},
        {"tokens", file.tokens.size()},
        {"subsequences", t.subsequences},
        {"compression_ratio", t.faces ? double(file.tokens.size()) / (9.0 * double(t.faces)) : 0.0},
        {"tokens_per_face", t.faces ? double(file.tokens.size()) / double(t.faces) : 0.0},
        {"collapsed_by_quantization", prepared.requantize.degenerate_faces + prepared.requantize.duplicate_faces},
    };
    file.stats_json = stats.dump();
    if (args->bos_eos) {
      file.tokens.insert(file.tokens.begin(), token::kBos);
      file.tokens.push_back(token::kEos);
    }
    write_token_file(args->out, file, args->raw);
  });
}

}  // namespace edgebench::cli
