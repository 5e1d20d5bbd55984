#include <malloc.h>

#include "commands.h"

int main(int argc, char** argv) {
  // Reuse freed memory instead of returning large blocks to the kernel after every mesh (each
  // return costs page faults on the next mesh: 5% of prep's time on the corpus).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{"edgebench: tokenize, prepare and evaluate artistic meshes (EdgeRunner family)"};
  app.require_subcommand(1);
  edgebench::cli::add_tokenize(app);
  edgebench::cli::add_detokenize(app);
  edgebench::cli::add_stats(app);
  edgebench::cli::add_prep(app);
  edgebench::cli::add_render_forwarder(app);
  edgebench::cli::add_merge(app);
  edgebench::cli::add_eval(app);
  edgebench::cli::add_metrics(app);
  edgebench::cli::add_report(app);
  return edgebench::cli::run_app(app, argc, argv);
}
