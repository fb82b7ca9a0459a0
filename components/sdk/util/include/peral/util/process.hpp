#pragma once
// Starting child processes: one fork + exec for the experiment runner, tools and tests. All
// memory is prepared before fork(), so the child only makes system calls (safe in a process with
// threads, e.g. Fast DDS's).
#include <sys/types.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace peral::util {

struct SpawnOptions {
  std::vector<std::string> args;                ///< args[0]: the executable's path
  std::optional<std::vector<std::string>> env;  ///< "K=V" entries; nullopt = inherit
  std::string log;              ///< stdout + stderr to this file (truncated); empty = inherit
  bool stdin_null{false};       ///< stdin from /dev/null
  bool own_group{false};        ///< own process group (a terminal's Ctrl-C reaches only the parent)
  bool die_with_parent{false};  ///< SIGTERM when the parent dies (Linux)
  std::vector<std::pair<int, int>> fds;  ///< dup2(first, second) in the child
  int close_from{-1};  ///< close every fd >= this in the child (after the dup2s); -1 = keep
};

/// Start the child; its pid, or -1 when fork() fails (exec failures exit the child with 127).
pid_t spawn_process(const SpawnOptions& o);
/// Block until `pid` ends: its exit code, or 128 + signal number.
int wait_exit(pid_t pid);
/// A waitpid() status in words ("exit code 2", "killed by signal Killed").
std::string describe_exit(int status);

}  // namespace peral::util
