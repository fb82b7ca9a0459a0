#include "peral/experiment/child_env.hpp"

#include <cstring>

namespace peral::experiment {

const std::vector<EnvSetting>& child_env_settings() {
  static const std::vector<EnvSetting> s{
      {"OMP_WAIT_POLICY", "PASSIVE", "idle OpenMP workers sleep instead of spinning"},
      {"GOMP_SPINCOUNT", "0",
       "libgomp: no spinning before sleeping (what PASSIVE implies, made explicit)"},
      {"OMP_NUM_THREADS", "1",
       "one OpenMP thread per run: lockstep runs are serial, parallelism is --jobs"},
  };
  return s;
}

std::vector<std::string> child_environment(const char* const* parent) {
  std::vector<std::string> env;
  for (auto p = parent; p && *p; ++p) env.emplace_back(*p);
  for (const auto& s : child_env_settings()) {
    const std::size_t n = std::strlen(s.name);
    bool set = false;
    for (const auto& e : env)
      set = set || (e.size() > n && e.compare(0, n, s.name) == 0 && e[n] == '=');
    if (!set) env.push_back(std::string(s.name) + "=" + s.value);
  }
  return env;
}

}  // namespace peral::experiment
