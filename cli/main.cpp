#include <csignal>
#include <cstdio>
#include <exception>

#include "commands.h"

int main(int argc, char** argv) {
  // Over a file-size limit (ulimit -f), write() should fail with EFBIG and reach our error
  // handling (a clear message, no half shard under a final name) instead of killing us.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"edgebench: tokenize, prepare and evaluate artistic meshes (EdgeRunner family)"};
  app.require_subcommand(1);
  edgebench::cli::add_tokenize(app);
  edgebench::cli::add_detokenize(app);
  edgebench::cli::add_stats(app);
  edgebench::cli::add_prep(app);
  edgebench::cli::add_render(app);
  edgebench::cli::add_merge(app);
  edgebench::cli::add_eval(app);
  edgebench::cli::add_metrics(app);
  edgebench::cli::add_report(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const edgebench::cli::Exit& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edgebench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
