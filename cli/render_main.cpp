// edgebench-render: the `render` subcommand's own binary (see cmd_render_forward.cpp).
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"edgebench render: G-Objaverse-style conditioning views with Embree (SPEC 6)", "edgebench render"};
  edgebench::cli::add_render(app);
  return edgebench::cli::run_app(app, argc, argv);
}
