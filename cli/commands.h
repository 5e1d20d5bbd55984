// One function per subcommand: each adds its options to the app and sets the callback.
// Subcommands only parse arguments and call the libraries.
#pragma once
#include <CLI/CLI.hpp>

namespace edgebench::cli {

void add_tokenize(CLI::App& app);
void add_detokenize(CLI::App& app);
void add_stats(CLI::App& app);
void add_prep(CLI::App& app);
void add_merge(CLI::App& app);
void add_eval(CLI::App& app);
void add_metrics(CLI::App& app);
void add_report(CLI::App& app);
void add_render(CLI::App& app);

// Thrown by a subcommand to end the program with this exit code after printing the message.
struct Exit {
  int code;
};

}  // namespace edgebench::cli
