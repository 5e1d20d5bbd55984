// edgebench-render: the `render` subcommand's own binary (see cmd_render_forward.cpp).
#include "commands.h"
#include "edgebench/batch/malloc_tuning.h"
#include "edgebench/core/version.h"

int main(int argc, char** argv) {
  edgebench::keep_freed_memory();  // 6 MB of images per view: kept for the next view, not re-faulted
  CLI::App app{"edgebench render: G-Objaverse-style conditioning views with Embree (SPEC 6)", "edgebench render"};
  app.set_version_flag("--version", std::string("edgebench ") + edgebench::kVersion);
  edgebench::cli::add_render(app);
  return edgebench::cli::run_app(app, argc, argv);
}
