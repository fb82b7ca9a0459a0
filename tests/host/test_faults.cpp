// A throwing component is isolated; policies; stop() runs in reverse order.
#include <gtest/gtest.h>

#include "harness.hpp"
#include "peral/host/host.hpp"

using peral::testing::Harness;

namespace {
// The examples (talker) and the test-only thrower.
const std::vector<std::string> kPlugins{PERAL_PLUGIN_DIR, PERAL_TEST_PLUGIN_DIR};
}  // namespace

TEST(Faults, ThrowingComponentDoesNotStopOthers) {
  Harness h({.plugin_path = kPlugins});
  h.add("thrower", "bad", "{after_ticks: 3, period: 0.1}");
  h.add("talker", "good", "{rate: 10}");
  auto& chatter = h.record<peral::msg::Blob>("chatter");
  auto& diag = h.record<peral::msg::Diagnostics>("diagnostics");
  h.start();
  h.run_for(2.0);
  EXPECT_TRUE(h.failed("bad"));
  EXPECT_FALSE(h.failed("good"));
  EXPECT_EQ(chatter.size(), 20u);  // kept running after the failure at 0.3 s
  bool reported = false;
  for (auto& d : diag)
    if (d.msg->component() == "bad" && d.msg->level() == 2 &&
        d.msg->text().find("deliberate failure") != std::string::npos)
      reported = true;
  EXPECT_TRUE(reported);
}

TEST(Faults, StopPolicyEndsTheRun) {
  peral::host::HostConfig cfg;
  cfg.sim_clock = true;
  cfg.dds.enabled = false;
  cfg.on_failure = "stop";
  cfg.plugin_path = {PERAL_PLUGIN_DIR, PERAL_TEST_PLUGIN_DIR};
  cfg.components.push_back({"bad", "thrower", YAML::Load("{after_ticks: 2, period: 0.5}"), {}, 1});
  peral::host::Host h(cfg);
  h.configure();
  auto r = h.run_for(10.0);
  EXPECT_EQ(r.stop_reason, "failure: bad");
  EXPECT_NEAR(r.sim_seconds, 1.0, 1e-9);
  ASSERT_EQ(r.failed.size(), 1u);
}
