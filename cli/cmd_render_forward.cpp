#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "commands.h"

namespace edgebench::cli {

// `edgebench render ...` runs `edgebench-render ...` (cli/render_main.cpp), a binary
// beside `edgebench`: OpenImageIO pulls in some 200 shared libraries, whose loading would add
// most of a second to every other subcommand's start.
void add_render_forwarder(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render G-Objaverse-style conditioning views with Embree (SPEC 6; edgebench-render)");
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->callback([cmd] {
    const std::string binary = sibling_binary("edgebench-render");
    std::vector<std::string> args = {binary};
    for (const std::string& a : cmd->remaining()) args.push_back(a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    throw std::runtime_error("cannot run " + binary + ": " + std::strerror(errno));
  });
}

}  // namespace edgebench::cli
