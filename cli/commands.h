// One function per subcommand: each adds its options to the app and sets the callback.
// Subcommands only parse arguments and call the libraries.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace edgebench::cli {

void add_tokenize(CLI::App& app);
void add_detokenize(CLI::App& app);
void add_stats(CLI::App& app);
void add_prep(CLI::App& app);
void add_merge(CLI::App& app);
void add_eval(CLI::App& app);
void add_metrics(CLI::App& app);
void add_report(CLI::App& app);
void add_render(CLI::App& app);          // edgebench-render only
void add_render_forwarder(CLI::App& app);  // edgebench: runs edgebench-render

// argv of the loader helper of edgebench::MeshLoader: edgebench-load-worker beside this binary.
std::vector<std::string> load_worker_command();

// Parses and runs; prints errors; returns the exit code.
int run_app(CLI::App& app, int argc, char** argv);

// Thrown by a subcommand to end the program with this exit code after printing the message.
struct Exit {
  int code;
};

}  // namespace edgebench::cli
