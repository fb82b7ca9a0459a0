#include <gtest/gtest.h>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "synthetic_scene.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Scene;

namespace {

// Scan `scene` from each view (LiDAR ~0.3 m above the local ground), map it, detect.
DetectorResult map_and_detect(const Scene& scene, const std::vector<Eigen::Vector3d>& views, int rays = 20000,
                              unsigned seed = 1, const std::vector<Eigen::Vector3f>& noise = {}) {
  std::mt19937 rng(seed);
  OccupancyMapper m;
  for (const auto& v : views)
    for (int k = 0; k < 2; ++k) m.insert(scene.scan(v, rays, rng), v.cast<float>());
  if (!noise.empty()) m.insert(noise, Eigen::Vector3f(0, 0, 0.3f));
  return GroundTargetDetector().detect(m.occupied_centres());
}

std::vector<Eigen::Vector3d> ring(const Eigen::Vector2d& c, double r, double z = 0.3) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 4; ++i) v.emplace_back(c.x() + r * std::cos(i * M_PI / 2 + 0.3), c.y() + r * std::sin(i * M_PI / 2 + 0.3), z);
  return v;
}

std::string describe(const DetectorResult& r) {
  std::string s = "input " + std::to_string(r.input_voxels) + " band " + std::to_string(r.band_voxels) + " clusters " +
                  std::to_string(r.clusters) + " rej size/extent/height/fill/tall " + std::to_string(r.rejected_size) +
                  "/" + std::to_string(r.rejected_extent) + "/" + std::to_string(r.rejected_height) + "/" +
                  std::to_string(r.rejected_fill) + "/" + std::to_string(r.rejected_tall);
  for (const auto& d : r.detections)
    s += "\n  det at (" + std::to_string(d.position.x()) + ", " + std::to_string(d.position.y()) + ", " +
         std::to_string(d.position.z()) + ") ext " + std::to_string(d.extent.x()) + " x " + std::to_string(d.extent.y()) +
         " x " + std::to_string(d.extent.z()) + " fill " + std::to_string(d.fill);
  return s;
}

}  // namespace

TEST(GroundTargetDetector, DummyOnFlatFloorFoundWithin20cm) {
  for (double yaw : {0.4, 2.0}) {
    Scene s;
    s.room(10, 10, 2.5);
    const Eigen::Vector3d truth = s.dummy({1.0, 0.5, 0.0}, yaw);
    const auto r = map_and_detect(s, ring({1.0, 0.5}, 2.2));
    ASSERT_EQ(r.detections.size(), 1u) << "yaw " << yaw << ": " << describe(r);
    EXPECT_LT((r.detections[0].position - truth).norm(), 0.2) << describe(r);
    EXPECT_NEAR(r.detections[0].extent.x(), 1.71, 0.25) << describe(r);
  }
}

TEST(GroundTargetDetector, DummyOnRampFoundWithin20cm) {
  for (double yaw : {M_PI / 2, 0.0}) {  // across and along the 14 deg slope
    Scene s;
    s.room(12, 10, 2.5);
    s.ramp(-1.0, 0.0, 5.0, 3.0, 14.0);
    const Eigen::Vector3d base = s.ramp_surface(1.2, 0.0);
    const Eigen::Vector3d truth = s.dummy(base, yaw, s.ramp_rotation());
    std::vector<Eigen::Vector3d> views{{-1.5, 0.0, 0.3}};
    for (auto [x, y] : {std::pair{1.2, -1.2}, {1.2, 1.2}, {3.0, 0.0}}) views.push_back(s.ramp_surface(x, y) + Eigen::Vector3d(0, 0, 0.3));
    const auto r = map_and_detect(s, views);
    ASSERT_EQ(r.detections.size(), 1u) << "yaw " << yaw << ": " << describe(r);
    EXPECT_LT((r.detections[0].position - truth).norm(), 0.2) << describe(r);
  }
}

TEST(GroundTargetDetector, BoxesOfSimilarHeightButWrongFootprintAreRejected) {
  Scene s;
  s.room(10, 10, 2.5);
  s.box({1.0, 0.5, 0.125}, {1.0, 1.0, 0.25});  // square
  s.box({-1.5, -1.5, 0.125}, {2.6, 0.5, 0.25});  // too long
  s.box({-1.5, 1.8, 0.125}, {1.6, 0.15, 0.25});  // too narrow
  const auto r = map_and_detect(s, ring({0, 0}, 2.5));
  EXPECT_TRUE(r.detections.empty()) << describe(r);
  EXPECT_GT(r.clusters, 2u);
}

// Seen in the simulated lab: two crates side by side (0.4 and 0.3 m tall) cluster into a
// 1.3 x 0.7 m object; and the tactical hall's 1.2 x 0.8 x 0.3 m pallet.
TEST(GroundTargetDetector, AdjacentCratesAndPalletAreRejected) {
  Scene s;
  s.room(10, 10, 2.5);
  s.box({-1.2, -2.3, 0.2}, {0.6, 0.4, 0.4}, peral::mapping::testing::rot_zy(20 * M_PI / 180, 0));
  s.box({-0.6, -2.5, 0.15}, {0.4, 0.4, 0.3}, peral::mapping::testing::rot_zy(-10 * M_PI / 180, 0));
  s.box({1.5, 1.0, 0.15}, {1.2, 0.8, 0.3});
  const auto r = map_and_detect(s, ring({0, -0.7}, 2.3));
  EXPECT_TRUE(r.detections.empty()) << describe(r);
}

TEST(GroundTargetDetector, ChairAndTallBoxGiveNoDetection) {
  Scene s;
  s.room(10, 10, 2.5);
  s.chair(1.0, 0.5);
  s.chair(1.6, 0.5);
  s.box({-1.5, 0.0, 0.5}, {1.7, 0.5, 1.0});  // person-sized footprint, but 1 m tall (a cabinet)
  const auto r = map_and_detect(s, ring({0, 0.3}, 2.5));
  EXPECT_TRUE(r.detections.empty()) << describe(r);
}

TEST(GroundTargetDetector, EmptyFloorGivesNoDetection) {
  Scene s;
  s.room(10, 10, 2.5);
  const auto r = map_and_detect(s, ring({0, 0}, 2.0));
  EXPECT_TRUE(r.detections.empty()) << describe(r);
  EXPECT_GT(r.ground_cells, 500u);
}

TEST(GroundTargetDetector, NoiseAndSparseObservationsGiveNoPhantoms) {
  Scene s;
  s.room(10, 10, 2.5);
  s.chair(1.0, -1.0);
  s.box({-1.5, 1.5, 0.15}, {0.8, 0.6, 0.3});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> xy(-4, 4), z(0.0f, 0.6f);
  std::vector<Eigen::Vector3f> noise;
  for (int i = 0; i < 4000; ++i) noise.emplace_back(xy(rng), xy(rng), z(rng));
  std::vector<Eigen::Vector3d> views;
  for (int i = 0; i < 10; ++i) views.emplace_back(xy(rng) * 0.7, xy(rng) * 0.7, 0.3);
  const auto r = map_and_detect(s, views, 800, 5, noise);
  EXPECT_TRUE(r.detections.empty()) << describe(r);
  EXPECT_GT(r.band_voxels, 1000u);  // the noise did reach the band
}

TEST(GroundTargetDetector, EmptyInputIsFine) {
  const auto r = GroundTargetDetector().detect({});
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(r.input_voxels, 0u);
}
