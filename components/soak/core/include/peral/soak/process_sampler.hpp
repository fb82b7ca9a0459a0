#pragma once
// CPU time and memory of another process from /proc (Linux): what a soak measures of the robot
// process without touching it.
#include <optional>
#include <string>
#include <sys/types.h>

namespace peral::soak {

struct ProcessSample {
  double cpu_s{0};        ///< [s] user + system CPU time so far
  double rss_mb{0};       ///< [MB] resident set size now
  double peak_rss_mb{0};  ///< [MB] high-water mark (VmHWM)
  int threads{0};
};

/// nullopt when the process is gone or /proc is unreadable.
std::optional<ProcessSample> sample_process(pid_t pid);

}  // namespace peral::soak
