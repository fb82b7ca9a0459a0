// Harness, lockstep determinism and zero-copy in-process delivery.
#include <gtest/gtest.h>

#include "harness.hpp"
#include "peral/host/host.hpp"

using peral::testing::Harness;

namespace {
std::vector<std::pair<std::int64_t, std::uint64_t>> chatter_run(std::uint64_t seed) {
  Harness h({.seed = seed});
  h.add("talker", "fast", "{rate: 50, topic: chatter}");
  h.add("talker", "slow", "{rate: 8, topic: chatter}");
  auto& rec = h.record<peral::msg::Blob>("chatter");
  h.start();
  h.run_for(3.0);
  std::vector<std::pair<std::int64_t, std::uint64_t>> out;
  for (auto& r : rec) out.emplace_back(r.at.ns, r.msg->seq() * 1000 + r.msg->data().size());
  return out;
}
}  // namespace

TEST(Harness, TimersFireAtSimRate) {
  Harness h;
  h.add("talker", "t", "{rate: 20}");
  auto& rec = h.record<peral::msg::Blob>("chatter");
  h.start();
  h.run_for(1.0);
  ASSERT_EQ(rec.size(), 20u);
  EXPECT_EQ(rec.front().at.ns, 50'000'000);
  EXPECT_EQ(rec.back().at.ns, 1'000'000'000);
  EXPECT_EQ(h.now().ns, 1'000'000'000);
  for (std::size_t i = 0; i < rec.size(); ++i) EXPECT_EQ(rec[i].msg->seq(), i);
}

TEST(Harness, LockstepIsDeterministic) {
  auto a = chatter_run(1), b = chatter_run(1);
  ASSERT_EQ(a.size(), 150u + 24u);
  EXPECT_EQ(a, b);
}

TEST(Harness, RemapRenamesTopics) {
  Harness h;
  h.add("talker", "t", "{rate: 10}", "{chatter: other}");
  auto& plain = h.record<peral::msg::Blob>("chatter");
  auto& other = h.record<peral::msg::Blob>("other");
  h.start();
  h.run_for(0.5);
  EXPECT_TRUE(plain.empty());
  EXPECT_EQ(other.size(), 5u);
}

TEST(Harness, InProcessDeliveryIsZeroCopy) {
  Harness h;
  auto& rec = h.record<peral::msg::Blob>("blob");
  h.start();
  auto msg = std::make_shared<const peral::msg::Blob>();
  h.host().publish_external("blob", peral::type_ops<peral::msg::Blob>(), peral::Qos::state(), msg);
  h.spin();
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_EQ(rec[0].msg.get(), msg.get());  // the very same object, no serialization
}

TEST(Harness, TopicTypeMismatchIsAnError) {
  Harness h;
  h.record<peral::msg::Blob>("x");
  EXPECT_THROW(h.record<peral::msg::Clock>("x"), peral::ConfigError);
}
