#include <gtest/gtest.h>

#include "peral/mapping/target_tracker.hpp"

using namespace peral::mapping;

namespace {
Detection det(double x, double y) {
  Detection d;
  d.position = {x, y, 0.1};
  d.extent = {1.7, 0.45, 0.24};
  return d;
}
}  // namespace

TEST(TargetTracker, StableIdAndGrowingConfidence) {
  TargetTracker tr;
  double last = 0;
  for (int i = 0; i < 6; ++i) {
    const auto confirmed = tr.update({det(2.0 + 0.03 * (i % 2), 1.0)}, i * 1'000'000'000LL);
    ASSERT_EQ(tr.tracks().size(), 1u);
    EXPECT_EQ(tr.tracks()[0].id, 1u);
    EXPECT_GT(tr.tracks()[0].confidence, last);
    last = tr.tracks()[0].confidence;
    EXPECT_EQ(confirmed.size(), i == 2 ? 1u : 0u);  // confirmed on the third observation
    EXPECT_EQ(tr.tracks()[0].confirmed, i >= 2);
  }
  EXPECT_EQ(tr.tracks()[0].first_seen_ns, 0);
}

TEST(TargetTracker, OneOffDetectionIsNeverConfirmedAndDrops) {
  TargetTracker tr;
  tr.update({det(0, 0)}, 0);
  for (int i = 1; i <= 4; ++i) tr.update({}, i);
  EXPECT_TRUE(tr.tracks().empty());
}

TEST(TargetTracker, TwoTargetsKeepTheirIds) {
  TargetTracker tr;
  for (int i = 0; i < 4; ++i) tr.update(i % 2 ? std::vector{det(5, 0), det(0, 0)} : std::vector{det(0, 0), det(5, 0)}, i);
  ASSERT_EQ(tr.tracks().size(), 2u);
  for (const auto& t : tr.tracks()) EXPECT_NEAR(t.det.position.x(), t.id == 1 ? 0.0 : 5.0, 1e-9);
}
