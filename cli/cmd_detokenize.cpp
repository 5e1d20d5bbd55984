// edgebench detokenize FILE --out MESH.{obj,ply} [--partial]
#include <cstdio>

#include "commands.h"
#include "tokenizer_options.h"
#include "edgebench/load/write.h"
#include "edgebench/tokenizer/token_file.h"

namespace edgebench::cli {

void add_detokenize(CLI::App& app) {
  struct Args {
    std::string in, out, tokenizer;
    bool partial = false, raw = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("detokenize", "Decode a token file (.json or .npy) into a mesh");
  cmd->add_option("tokens", args->in, "token file")->required();
  cmd->add_option("--out", args->out, "output mesh (.obj or .ply)")->required();
  cmd->add_option("--tokenizer", args->tokenizer, "override the file's tokenizer (needed for .npy): " + tokenizer_option_help("edgerunner"));
  cmd->add_flag("--partial", args->partial, "on an invalid sequence, write what decoded before the error");
  cmd->add_flag("--raw", args->raw, "the file holds the public code's raw ids");
  cmd->callback([args] {
    std::optional<TokenizerKind> kind;
    if (!args->tokenizer.empty()) {
      kind = parse_tokenizer_name(args->tokenizer);
      if (!kind) throw CLI::ValidationError("--tokenizer", unknown_tokenizer_message(args->tokenizer));
    }
    TokenFile file = read_token_file(args->in, kind, args->raw);
    DecodeResult r = detokenize(file.tokenizer, file.tokens, file.bins);
    if (!r.ok()) {
      std::fprintf(stderr, "edgebench: %s: invalid sequence at token %zu: %s (%zu faces decoded before it)\n",
                   args->in.c_str(), r.error->index, r.error->reason.c_str(), r.mesh.face_count());
      if (!args->partial) throw Exit{2};
    }
    write_mesh(args->out, dequantize_mesh(r.mesh));
    std::fprintf(stderr, "edgebench: wrote %s: %zu vertices, %zu faces\n", args->out.c_str(), r.mesh.vertex_count(),
                 r.mesh.face_count());
    if (!r.ok()) throw Exit{2};
  });
}

}  // namespace edgebench::cli
