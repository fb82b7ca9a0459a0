// StationState: trail, staleness, latched topics, targets kept when no longer reported, robot
// restarts, completeness history bounded; map grid from a real OcTree.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <nlohmann/json.hpp>

#include "peral/station/station_state.hpp"
#include "peral/station/top_down_map.hpp"

using namespace peral::station;
using nlohmann::json;

TEST(StationState, TrailRatesAndStaleness) {
  StationState s({3.0});
  for (int i = 0; i < 50; ++i) {
    double t = i * 0.1;
    s.on_topic("odom", t);
    s.on_odom({0.015 * i, 0, 0, 0}, t, t);
  }
  s.on_topic("map/octomap", 0.5, true);
  auto j = json::parse(s.state_json(5.0));
  EXPECT_EQ(j["trail"].size(), 25u) << "points at least 2 cm apart";
  EXPECT_FALSE(j["pose"]["stale"].get<bool>());
  auto rate_of = [&](const json& jj, const std::string& topic) {
    for (auto& t : jj["topics"])
      if (t["topic"] == topic) return t;
    return json();
  };
  EXPECT_NEAR(rate_of(j, "odom")["rate"].get<double>(), 10.0, 0.2);
  auto later = json::parse(s.state_json(20.0));
  EXPECT_TRUE(later["pose"]["stale"].get<bool>()) << "15 s without odom";
  EXPECT_EQ(rate_of(later, "odom")["rate"].get<double>(), 0.0);
  EXPECT_FALSE(rate_of(later, "map/octomap")["stale"].get<bool>())
      << "latched topics are not stale";
}

TEST(StationState, TargetsAreKeptAndMarkedAndRestartsStartANewTrail) {
  StationState s;
  TargetView a;
  a.id = 1;
  a.confirmed = true;
  a.confidence = 0.9;
  s.on_topic("targets", 1.0);
  s.on_targets({a}, 1.0);
  TargetView b = a;
  b.id = 2;
  b.retracted = true;
  s.on_topic("targets", 2.0);
  s.on_targets({b}, 2.0);
  auto j = json::parse(s.state_json(2.0));
  ASSERT_EQ(j["targets"].size(), 2u);
  EXPECT_TRUE(j["targets"][0]["dropped"].get<bool>()) << "target 1 no longer reported";
  EXPECT_TRUE(j["targets"][1]["retracted"].get<bool>());
  s.on_odom({1, 1, 0, 0}, 100.0, 3.0);
  s.on_odom({2, 2, 0, 0}, 0.5, 4.0);  // robot clock went back: restarted
  EXPECT_EQ(s.restarts(), 1u);
  EXPECT_EQ(json::parse(s.state_json(4.0))["trail"].size(), 1u);
}

TEST(StationState, HistoryStaysBounded) {
  StationStateOptions o;
  o.max_history = 100;
  StationState s(o);
  for (int i = 0; i < 10000; ++i)
    s.on_stats(i / 10000.0, 0, static_cast<std::uint32_t>(i), 10, i * 0.5);
  auto h = json::parse(s.state_json(0))["completeness"]["history"];
  EXPECT_LE(h.size(), 100u);
  EXPECT_GE(h.size(), 50u);
  EXPECT_GT(h.back()[0].get<double>(), 4900.0) << "the latest sample is kept";
}

TEST(TopDownMap, HeightsOfTheHighestVoxelPerCell) {
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 10; ++i)
    tree.updateNode(octomap::point3d(0.05f + 0.1f * float(i), 0.05f, 0.05f), true);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 1.05f), true);
  auto g = top_down(tree);
  EXPECT_EQ(g.width, 10);
  EXPECT_EQ(g.height, 1);
  EXPECT_GT(g.cells[0], g.cells[5]) << "cell 0 has the 1 m voxel";
  EXPECT_GT(g.cells[5], 0);
  EXPECT_EQ(base64({'M', 'a', 'n'}), "TWFu");
  EXPECT_EQ(base64({'M', 'a'}), "TWE=");
  auto empty = top_down_from_binary(reinterpret_cast<const std::uint8_t*>("junk"), 4, 0.1);
  EXPECT_EQ(empty.width, 0);
}

#include "peral/station/voxel_preview.hpp"

TEST(VoxelPreview, OnePointPerVoxelAndNeverMoreThanTheCap) {
  std::vector<PreviewPoint> in;
  for (int i = 0; i < 100000; ++i)
    in.push_back(
        {static_cast<float>(i % 1000) * 0.01f, static_cast<float>(i / 1000) * 0.01f, 0.f, 1.f});
  in.push_back({NAN, 0, 0, 0});
  auto r = voxel_preview(in, 0.1, 1000000);
  EXPECT_EQ(r.input, 100000u);
  EXPECT_EQ(r.voxels, 100u * 10u);  // 10 m x 1 m at 0.1 m
  EXPECT_EQ(r.points.size(), r.voxels);
  auto capped = voxel_preview(in, 0.1, 300);
  EXPECT_EQ(capped.points.size(), 300u);
  EXPECT_LE(capped.points.size() * 20, 100000u);
}
