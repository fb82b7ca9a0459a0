#pragma once
// Helpers for tests that run real processes (`peral run`, `peral experiment`) and read files.
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "peral/util/process.hpp"

namespace peral::testing {

/// Whole file as a string ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Start `args` (args[0] is the binary), stdout and stderr to `log`.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  util::SpawnOptions o;
  o.args = args;
  o.log = log.string();
  return util::spawn_process(o);
}

using util::wait_exit;

}  // namespace peral::testing
