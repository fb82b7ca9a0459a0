// ReturnHeights: surface heights inside map voxels, on the map's own grid.
#include <gtest/gtest.h>

#include <cmath>

#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/return_heights.hpp"

using namespace peral::mapping;

TEST(ReturnHeights, HighestAndMeanPerVoxelOnTheMapsGrid) {
  ReturnHeights h;
  const Eigen::Vector3f o(0, 0, 0.2f);
  // Two returns just below the 0.25 m boundary, one just above it: two voxels.
  h.add({{1.01f, 0.02f, 0.241f}, {1.02f, 0.03f, 0.249f}, {1.03f, 0.04f, 0.2502f}}, o);
  EXPECT_EQ(h.voxels(), 2u);
  EXPECT_FLOAT_EQ(h.highest({1.025f, 0.025f, 0.225f}), 0.249f);
  EXPECT_NEAR(h.mean({1.025f, 0.025f, 0.225f}), 0.245f, 1e-6);
  EXPECT_FLOAT_EQ(h.highest({1.025f, 0.025f, 0.275f}), 0.2502f);
  EXPECT_TRUE(std::isnan(h.highest({1.025f, 0.025f, 0.325f})));  // nothing there
  // The voxel of a return is the one the octree puts it in, also right at boundaries.
  OccupancyMapper m;
  for (float z : {0.15f, 0.2f, 0.25f, 0.3f, -0.05f, 0.0f}) {
    const Eigen::Vector3f p(-0.35f, 0.1f, z);
    ReturnHeights one;
    one.add({p}, o);
    const auto k = m.tree().coordToKey(double(p.x()), double(p.y()), double(p.z()));
    const auto c = m.tree().keyToCoord(k);
    EXPECT_FLOAT_EQ(one.highest(Eigen::Vector3f(float(c.x()), float(c.y()), float(c.z()))), z)
        << "z " << z;
  }
}

TEST(ReturnHeights, KeepsWhatTheMapTakesAsHitsInsideTheBand) {
  ReturnHeightsConfig cfg;
  cfg.z_min = -1.0;
  cfg.z_max = 2.5;
  ReturnHeights h(cfg);
  const Eigen::Vector3f o(0, 0, 0.2f), nan(NAN, 0, 0);
  h.add({{0.05f, 0, 0.2f},      // closer than min_range (the robot itself)
         {13.0f, 0, 0.2f},      // beyond max_range: not a hit
         {2.0f, 0, 2.6f},       // above the band
         {2.0f, 0, -1.1f},      // below it
         nan,                   // not a point
         {2.0f, 0.0f, 0.12f}},  // kept
        o);
  EXPECT_EQ(h.voxels(), 1u);
  EXPECT_FLOAT_EQ(h.highest({2.025f, 0.025f, 0.125f}), 0.12f);
  cfg.max_voxels = 1;
  ReturnHeights full(cfg);
  full.add({{2.0f, 0, 0.12f}, {3.0f, 0, 0.12f}, {2.01f, 0.01f, 0.13f}}, o);
  EXPECT_EQ(full.voxels(), 1u);
  EXPECT_EQ(full.dropped(), 1u);  // the new voxel; the known one still takes returns
  EXPECT_FLOAT_EQ(full.highest({2.025f, 0.025f, 0.125f}), 0.13f);
}

TEST(ReturnHeights, VoxelsTheMapFreesAreForgotten) {
  OccupancyMapper m;
  ReturnHeights h;
  const Eigen::Vector3f o(0, 0, 0.2f), p(1.0f, 0.0f, 0.1f);
  h.add({p}, o);
  const auto k = m.tree().coordToKey(double(p.x()), double(p.y()), double(p.z()));
  const auto other = m.tree().coordToKey(1.5, 0.0, 0.1);
  // Only an occupied -> free flip forgets; a voxel becoming occupied keeps its returns.
  const std::vector<VoxelChange> became_occupied{{k, VoxelState::Unknown, VoxelState::Occupied}};
  h.forget_freed(became_occupied);
  EXPECT_EQ(h.voxels(), 1u);
  const std::vector<VoxelChange> freed{{other, VoxelState::Occupied, VoxelState::Free},
                                       {k, VoxelState::Occupied, VoxelState::Free}};
  h.forget_freed(freed);
  EXPECT_EQ(h.voxels(), 0u);
  EXPECT_TRUE(std::isnan(h.mean(p)));
}
