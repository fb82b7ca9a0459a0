#pragma once
// The environment every child the experiment runner starts (`peral run`, `peral world
// reference`) gets: the runner's own, plus thread-pool settings that stop library workers from
// busy-waiting. Why: each run is a lockstep (serial) process and `--jobs` runs share the cores,
// so an OpenMP worker that spins after a parallel region (libgomp's default: ~300k spins, about
// a millisecond, after every region) burns CPU another run needs and is counted in cpu_s.
#include <string>
#include <vector>

namespace peral::experiment {

struct EnvSetting {
  const char* name;
  const char* value;
  const char* why;
};

/// What the runner sets (README "Thread pools" lists the same).
const std::vector<EnvSetting>& child_env_settings();

/// `parent` ("NAME=VALUE" entries, e.g. from `environ`) plus every child_env_settings() entry
/// whose NAME `parent` does not already define (an explicit setting of the caller wins).
std::vector<std::string> child_environment(const char* const* parent);

}  // namespace peral::experiment
