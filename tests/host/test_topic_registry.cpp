// TopicRegistry: one type per topic, the first user's QoS, delivery to live subscribers only.
#include <gtest/gtest.h>

#include "peral/msgs.hpp"
#include "slot.hpp"
#include "topic_registry.hpp"

using peral::host::Slot;
using peral::host::TopicRegistry;

TEST(TopicRegistry, TypeMismatchNamesBothTypes) {
  TopicRegistry r;
  r.entry("x", peral::type_ops<peral::msg::Blob>(), peral::Qos::sensor(3), "a");
  try {
    r.entry("x", peral::type_ops<peral::msg::Clock>(), peral::Qos::state(), "b");
    FAIL() << "expected a ConfigError";
  } catch (const peral::ConfigError& e) {
    std::string s = e.what();
    EXPECT_NE(s.find("topic 'x'"), std::string::npos) << s;
    EXPECT_NE(s.find("but b uses"), std::string::npos) << s;
  }
}

TEST(TopicRegistry, FirstUserSetsQos) {
  TopicRegistry r;
  auto& t = r.entry("x", peral::type_ops<peral::msg::Blob>(), peral::Qos::sensor(3), "a");
  r.entry("x", peral::type_ops<peral::msg::Blob>(), peral::Qos::state(7), "b");
  EXPECT_EQ(t.qos.kind, peral::Qos::Kind::Sensor);
  EXPECT_EQ(t.qos.depth, 3);
  auto info = r.info();
  ASSERT_EQ(info.size(), 1u);
  EXPECT_EQ(info[0].qos, std::string(peral::Qos::sensor().name()));
}

TEST(TopicRegistry, DeliversToEachLiveSubscriberOnce) {
  TopicRegistry r;
  Slot live, dead;
  dead.failed = true;
  int got = 0;
  auto cb = std::make_shared<const peral::detail::ErasedCallback>(
      [&](const std::shared_ptr<const void>&) { ++got; });
  auto& t = r.entry("x", peral::type_ops<peral::msg::Blob>(), peral::Qos::state(), "a");
  t.add_subscriber({&live, cb});
  t.add_subscriber({&dead, cb});
  TopicRegistry::deliver(t, std::make_shared<const peral::msg::Blob>());
  EXPECT_EQ(live.box.size(), 1u);
  EXPECT_EQ(dead.box.size(), 0u);
  peral::host::Job job;
  ASSERT_TRUE(live.box.try_pop(job));
  job.fn();
  EXPECT_EQ(got, 1);
  EXPECT_EQ(t.published.load(), 1u);
  EXPECT_EQ(t.delivered.load(), 1u);
}
