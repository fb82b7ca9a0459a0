#pragma once
// Sub-commands of the `peral` CLI register themselves from their own cmd_*.cpp file, so each
// area (world, map, experiment, ...) owns its commands without touching main.cpp.
//
//   void add_world(CLI::App& app, peral::cli::Exit& exit) {
//     auto* w = app.add_subcommand("world", "...");
//     ... ->callback([&exit] { exit.code = do_it(); });
//   }
//   PERAL_CLI_COMMAND(add_world)
//
// Exit codes: 0 ok, 1 runtime failure, 2 bad usage or bad config (message on stderr).
#include <CLI/CLI.hpp>
#include <vector>

namespace peral::cli {

struct Exit {
  int code{0};
};
using CommandAdder = void (*)(CLI::App& app, Exit& exit);

inline std::vector<CommandAdder>& command_registry() {
  static std::vector<CommandAdder> adders;
  return adders;
}
inline bool register_command(CommandAdder a) {
  command_registry().push_back(a);
  return true;
}

}  // namespace peral::cli

#define PERAL_CLI_COMMAND(fn) \
  static const bool fn##_registered_ = ::peral::cli::register_command(&fn);
