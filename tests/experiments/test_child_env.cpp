// The runner's child environment: thread-pool settings added, the caller's own settings kept.
#include <gtest/gtest.h>

#include <algorithm>

#include "peral/experiment/child_env.hpp"

using peral::experiment::child_env_settings;
using peral::experiment::child_environment;

namespace {

int count(const std::vector<std::string>& env, const std::string& entry) {
  return static_cast<int>(std::count(env.begin(), env.end(), entry));
}

int count_name(const std::vector<std::string>& env, const std::string& name) {
  return static_cast<int>(std::count_if(env.begin(), env.end(), [&](const std::string& e) {
    return e.compare(0, name.size() + 1, name + "=") == 0;
  }));
}

TEST(ChildEnv, AddsThreadPoolSettingsAndKeepsTheParentsEntries) {
  const char* parent[] = {"PATH=/usr/bin", "HOME=/root", nullptr};
  const auto env = child_environment(parent);
  EXPECT_EQ(count(env, "PATH=/usr/bin"), 1);
  EXPECT_EQ(count(env, "HOME=/root"), 1);
  EXPECT_EQ(count(env, "OMP_WAIT_POLICY=PASSIVE"), 1);
  EXPECT_EQ(count(env, "GOMP_SPINCOUNT=0"), 1);
  EXPECT_EQ(count(env, "OMP_NUM_THREADS=1"), 1);
  EXPECT_EQ(env.size(), 2 + child_env_settings().size());
}

TEST(ChildEnv, AnExplicitSettingOfTheCallerWins) {
  const char* parent[] = {"OMP_WAIT_POLICY=ACTIVE", "OMP_NUM_THREADS_X=7", "OMP_NUM_THREADS",
                          nullptr};
  const auto env = child_environment(parent);
  EXPECT_EQ(count(env, "OMP_WAIT_POLICY=ACTIVE"), 1);
  EXPECT_EQ(count_name(env, "OMP_WAIT_POLICY"), 1);
  // Neither a longer name nor an entry without '=' defines OMP_NUM_THREADS.
  EXPECT_EQ(count(env, "OMP_NUM_THREADS=1"), 1);
  EXPECT_EQ(count(env, "GOMP_SPINCOUNT=0"), 1);
}

TEST(ChildEnv, EmptyOrMissingParent) {
  EXPECT_EQ(child_environment(nullptr).size(), child_env_settings().size());
  const char* none[] = {nullptr};
  EXPECT_EQ(child_environment(none).size(), child_env_settings().size());
}

}  // namespace
