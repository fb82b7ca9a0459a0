#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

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
    EXPECT_EQ(confirmed.confirmed.size(), i == 2 ? 1u : 0u);  // confirmed on the third observation
    EXPECT_EQ(tr.tracks()[0].confirmed(), i >= 2);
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
  for (int i = 0; i < 4; ++i)
    tr.update(i % 2 ? std::vector{det(5, 0), det(0, 0)} : std::vector{det(0, 0), det(5, 0)}, i);
  ASSERT_EQ(tr.tracks().size(), 2u);
  for (const auto& t : tr.tracks()) EXPECT_NEAR(t.det.position.x(), t.id == 1 ? 0.0 : 5.0, 1e-9);
}

namespace {
/// A map that answers from a set of voxels (5 cm keys) still occupied; everything else is free.
struct FakeMap {
  std::set<std::tuple<int, int, int>> occupied;
  static std::tuple<int, int, int> key(const Eigen::Vector3f& p) {
    return {int(std::floor(p.x() / 0.05f)), int(std::floor(p.y() / 0.05f)),
            int(std::floor(p.z() / 0.05f))};
  }
  VoxelQuery query() const {
    return [this](const Eigen::Vector3f& p) {
      return occupied.count(key(p)) ? VoxelState::Occupied : VoxelState::Free;
    };
  }
};

Detection body_at(double x, double y, FakeMap& map) {
  Detection d = det(x, y);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 8; ++j) {
      d.cells.emplace_back(float(x - 0.75 + 0.05 * i + 0.025), float(y - 0.2 + 0.05 * j + 0.025),
                           0.125f);
      map.occupied.insert(FakeMap::key(d.cells.back()));
    }
  return d;
}
}  // namespace

TEST(TargetTracker, ConfirmedTargetWhoseVoxelsAreSeenFreeIsRetractedAndStaysListed) {
  TargetTracker tr;
  FakeMap map;
  const Detection d = body_at(2.0, 1.0, map);
  std::int64_t t = 0;
  const std::int64_t s = 1'000'000'000LL;
  for (int i = 0; i < 3; ++i, t += s) tr.update({d}, t, map.query());
  ASSERT_TRUE(tr.tracks()[0].confirmed());
  EXPECT_EQ(tr.tracks()[0].confirmed_ns, 2 * s);
  // Not detected any more, but the map still holds it: stays confirmed (the map keeps what it saw).
  for (int i = 0; i < 5; ++i, t += s) EXPECT_TRUE(tr.update({}, t, map.query()).retracted.empty());
  ASSERT_TRUE(tr.tracks()[0].confirmed());
  // The person walks away: the map re-observes the voxels free. Retracted on the second pass.
  map.occupied.clear();
  const std::int64_t gone = t;
  std::vector<std::uint32_t> retracted;
  for (int i = 0; i < 5 && retracted.empty(); ++i, t += s)
    retracted = tr.update({}, t, map.query()).retracted;
  ASSERT_EQ(retracted, std::vector<std::uint32_t>{1u});
  const Track& tk = tr.tracks()[0];
  EXPECT_EQ(tk.state, TrackState::Retracted);
  EXPECT_LE(tk.retracted_ns - gone, 2 * s);
  EXPECT_LT(tk.confidence, 0.1);
  EXPECT_FALSE(tk.confirmed());
  // A detection at the same place later is a new target, not the retracted one.
  FakeMap back;
  const Detection again = body_at(2.0, 1.0, back);
  tr.update({again}, t, back.query());
  ASSERT_EQ(tr.tracks().size(), 2u);
  EXPECT_EQ(tr.tracks()[1].id, 2u);
  EXPECT_EQ(tr.tracks()[0].state, TrackState::Retracted);
}

TEST(TargetTracker, PartlyClearedTargetKeepsItsConfirmation) {
  // Sparse carving takes a few voxels away; more than support_min remain: no retraction.
  TargetTracker tr;
  FakeMap map;
  const Detection d = body_at(0.0, 0.0, map);
  for (int i = 0; i < 3; ++i) tr.update({d}, i, map.query());
  int n = 0;
  for (auto it = map.occupied.begin(); it != map.occupied.end();)
    it = (n++ % 3 == 0) ? map.occupied.erase(it) : std::next(it);
  for (int i = 3; i < 10; ++i) EXPECT_TRUE(tr.update({}, i, map.query()).retracted.empty());
  EXPECT_TRUE(tr.tracks()[0].confirmed());
  EXPECT_NEAR(tr.tracks()[0].support, 2.0 / 3.0, 0.02);
}

TEST(TargetTracker, WithoutAMapConfirmedTracksNeverEnd) {
  TargetTracker tr;
  FakeMap map;
  const Detection d = body_at(0.0, 0.0, map);
  for (int i = 0; i < 3; ++i) tr.update({d}, i);
  for (int i = 3; i < 20; ++i) tr.update({}, i);
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_TRUE(tr.tracks()[0].confirmed());
}

TEST(TargetTracker, RetractedTracksAreBounded) {
  TrackerConfig cfg;
  cfg.max_retracted = 3;
  TargetTracker tr(cfg);
  std::int64_t t = 0;
  for (int k = 0; k < 6; ++k) {
    FakeMap map;
    const Detection d = body_at(3.0 * k, 0.0, map);
    for (int i = 0; i < 3; ++i) tr.update({d}, t++, map.query());
    map.occupied.clear();
    for (int i = 0; i < 2; ++i) tr.update({}, t++, map.query());
  }
  ASSERT_EQ(tr.tracks().size(), 3u);
  EXPECT_EQ(tr.tracks()[0].id, 4u);  // the oldest were forgotten
  for (const auto& tk : tr.tracks()) EXPECT_EQ(tk.state, TrackState::Retracted);
}
