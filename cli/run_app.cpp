#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "commands.h"

std::string edgebench::cli::sibling_binary(const std::string& name) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (self.parent_path() / name).string();
}

std::vector<std::string> edgebench::cli::load_worker_command() {
  // A separate small binary beside this one: it links only the loader, so a helper starts in
  // milliseconds.
  return {sibling_binary("edgebench-load-worker")};
}

void edgebench::cli::print_failure_reasons(const std::vector<std::pair<std::string, size_t>>& reasons) {
  for (size_t i = 0; i < reasons.size() && i < 5; ++i) std::printf("  %6zu  %s\n", reasons[i].second, reasons[i].first.c_str());
  if (reasons.size() > 5) std::printf("  (%zu more reasons in failures.jsonl)\n", reasons.size() - 5);
  std::fflush(stdout);
}

void edgebench::cli::exit_on_failure_rate(size_t failed, size_t inputs, std::optional<double> max_rate) {
  if (inputs == 0) return;
  const double rate = double(failed) / double(inputs);
  if (max_rate ? rate <= *max_rate : failed < inputs) return;
  std::fprintf(stderr, "edgebench: %zu of %zu inputs failed (%.1f%%), %s; see failures.jsonl\n", failed, inputs, 100 * rate,
               max_rate ? ("more than --max-failure-rate " + CLI::detail::to_string(*max_rate)).c_str() : "every input");
  throw Exit{3};
}

void edgebench::cli::add_max_failure_rate_option(CLI::App* cmd, std::optional<double>& rate) {
  cmd->add_option("--max-failure-rate", rate, "exit 3 when more than this share of the inputs fails (0..1; default: only when every input fails)")
      ->check(CLI::Range(0.0, 1.0));
}

const edgebench::MeshLoader& edgebench::cli::isolated_loader() {
  static const MeshLoader loader(IsolationOptions{.worker_command = load_worker_command()});
  return loader;
}

int edgebench::cli::run_app(CLI::App& app, int argc, char** argv) {
  // Over a file-size limit (ulimit -f), write() should fail with EFBIG and reach our error
  // handling (a clear message, no half shard under a final name) instead of killing us.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the message (or the help text)
    return code == 0 ? 0 : 2;      // every usage error is exit 2 (README, "Exit codes")
  } catch (const edgebench::cli::Exit& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edgebench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
