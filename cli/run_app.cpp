#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "commands.h"

std::vector<std::string> edgebench::cli::load_worker_command() {
  // A separate small binary beside this one: it links only the loader, so a helper starts in
  // milliseconds.
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return {(self.parent_path() / "edgebench-load-worker").string()};
}

int edgebench::cli::run_app(CLI::App& app, int argc, char** argv) {
  // Over a file-size limit (ulimit -f), write() should fail with EFBIG and reach our error
  // handling (a clear message, no half shard under a final name) instead of killing us.
  std::signal(SIGXFSZ, SIG_IGN);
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
