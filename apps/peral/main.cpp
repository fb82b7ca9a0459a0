// `peral`: the single entry point — host, checks, DDS tools, and the sub-commands each area
// registers (see commands.hpp).
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"PERAL: perception-aware motion control for a spherical LiDAR robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "peral 0.1.0");
  peral::cli::Exit exit;
  for (auto add : peral::cli::command_registry()) add(app, exit);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit.code;
}
