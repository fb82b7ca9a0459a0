#include <gtest/gtest.h>

#include <limits>
#include <tuple>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/return_heights.hpp"
#include "peral/mapping/voxel_query.hpp"
#include "synthetic_scene.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Scene;

namespace {

// Scan `scene` from each view (LiDAR ~0.3 m above the local ground), map it, detect.
DetectorResult map_and_detect(const Scene& scene, const std::vector<Eigen::Vector3d>& views,
                              int rays = 20000, unsigned seed = 1,
                              const std::vector<Eigen::Vector3f>& noise = {}) {
  std::mt19937 rng(seed);
  OccupancyMapper m;
  for (const auto& v : views)
    for (int k = 0; k < 2; ++k) m.insert(scene.scan(v, rays, rng), v.cast<float>());
  if (!noise.empty()) m.insert(noise, Eigen::Vector3f(0, 0, 0.3f));
  return GroundTargetDetector().detect(m.occupied_centres());
}

std::vector<Eigen::Vector3d> ring(const Eigen::Vector2d& c, double r, double z = 0.3) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 4; ++i)
    v.emplace_back(c.x() + r * std::cos(i * M_PI / 2 + 0.3),
                   c.y() + r * std::sin(i * M_PI / 2 + 0.3), z);
  return v;
}

std::string describe(const DetectorResult& r) {
  std::string s = "input " + std::to_string(r.input_voxels) + " band " +
                  std::to_string(r.band_voxels) + " clusters " + std::to_string(r.clusters) +
                  " rej size/extent/height/fill/tall " + std::to_string(r.rejected_size) + "/" +
                  std::to_string(r.rejected_extent) + "/" + std::to_string(r.rejected_height) +
                  "/" + std::to_string(r.rejected_fill) + "/" + std::to_string(r.rejected_tall) +
                  " shape/under " + std::to_string(r.rejected_shape) + "/" +
                  std::to_string(r.rejected_under);
  for (const auto& d : r.detections)
    s += "\n  det at (" + std::to_string(d.position.x()) + ", " + std::to_string(d.position.y()) +
         ", " + std::to_string(d.position.z()) + ") ext " + std::to_string(d.extent.x()) + " x " +
         std::to_string(d.extent.y()) + " x " + std::to_string(d.extent.z()) + " fill " +
         std::to_string(d.fill) + " cues " + std::to_string(d.shape.cues) + " contrast " +
         std::to_string(d.shape.contrast) + " end " + std::to_string(d.shape.end_width_ratio) +
         " flat " + std::to_string(d.shape.flat_top) + " under " +
         std::to_string(d.shape.under_free) + " observed " +
         std::to_string(d.shape.observed_slices) + "/" + std::to_string(d.shape.slices) +
         (d.split ? " split" : "");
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
    for (auto [x, y] : {std::pair{1.2, -1.2}, {1.2, 1.2}, {3.0, 0.0}})
      views.push_back(s.ramp_surface(x, y) + Eigen::Vector3d(0, 0, 0.3));
    const auto r = map_and_detect(s, views);
    ASSERT_EQ(r.detections.size(), 1u) << "yaw " << yaw << ": " << describe(r);
    EXPECT_LT((r.detections[0].position - truth).norm(), 0.2) << describe(r);
  }
}

TEST(GroundTargetDetector, BoxesOfSimilarHeightButWrongFootprintAreRejected) {
  Scene s;
  s.room(10, 10, 2.5);
  s.box({1.0, 0.5, 0.125}, {1.0, 1.0, 0.25});    // square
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

// ---- look-alikes, touching objects, occlusion (issue 15) ----

namespace {

using peral::mapping::testing::rot_zy;

/// Scene + a VoxelQuery over the mapper's octree (for the "nothing under it" veto).
struct Mapped {
  explicit Mapped(const MapperConfig& c = {}) : m(c) {}
  OccupancyMapper m;
  VoxelQuery query() const {
    return [this](const Eigen::Vector3f& p) {
      const auto* n = m.tree().search(double(p.x()), double(p.y()), double(p.z()));
      return !n                           ? VoxelState::Unknown
             : m.tree().isNodeOccupied(n) ? VoxelState::Occupied
                                          : VoxelState::Free;
    };
  }
};

/// Every ray carved (carve_rays 0): the free space beside the objects is observed, so the
/// narrow-end cue is measured (with the default budget most widths stay unobserved; the sim-level
/// test, test_detector_sim.cpp, covers that case).
/// `heights`: also keep the returns' heights and give them to the detector.
DetectorResult map_and_detect_q(const Scene& scene, const std::vector<Eigen::Vector3d>& views,
                                const DetectorConfig& cfg = {}, int rays = 20000,
                                bool heights = false) {
  std::mt19937 rng(7);
  MapperConfig mc;
  mc.carve_rays = 0;
  Mapped mp(mc);
  ReturnHeights h;
  for (const auto& v : views)
    for (int k = 0; k < 2; ++k) {
      const auto pts = scene.scan(v, rays, rng);
      mp.m.insert(pts, v.cast<float>());
      h.add(pts, v.cast<float>());
    }
  return GroundTargetDetector(cfg).detect(mp.m.occupied_centres(), mp.query(),
                                          heights ? &h : nullptr);
}

/// A horizontal cylinder (rolled carpet, duffel bag) lying on the floor, as a union of boxes whose
/// cross-sections step around the circle (at 5 cm voxels the staircase is below the resolution).
void lying_cylinder(Scene& s, const Eigen::Vector2d& c, double yaw, double length, double radius) {
  const Eigen::Matrix3d R = rot_zy(yaw, 0);
  for (double phi : {15.0, 30.0, 45.0, 60.0, 75.0}) {
    const double half_w = radius * std::cos(phi * M_PI / 180),
                 half_h = radius * std::sin(phi * M_PI / 180);
    s.box(Eigen::Vector3d(c.x(), c.y(), radius), {length, 2 * half_w, 2 * half_h}, R);
  }
}

/// A low bench on legs: a 5 cm seat whose top is at `height`, four 5 cm legs.
void bench_on_legs(Scene& s, const Eigen::Vector2d& c, double yaw, double length, double width,
                   double height) {
  const Eigen::Matrix3d R = rot_zy(yaw, 0);
  const Eigen::Vector3d o(c.x(), c.y(), 0);
  s.box(o + R * Eigen::Vector3d(0, 0, height - 0.025), {length, width, 0.05}, R);
  for (double ax : {-0.5, 0.5})
    for (double ay : {-0.5, 0.5})
      s.box(o + R * Eigen::Vector3d(ax * (length - 0.1), ay * (width - 0.1), (height - 0.05) / 2),
            {0.05, 0.05, height - 0.05}, R);
}

/// The look-alikes of issue 15, each on its own, spread over a 12 x 12 m room, with the views
/// that see them; `with_dummy` adds a real dummy among them.
Scene lookalike_room(std::vector<Eigen::Vector3d>& views, bool with_dummy,
                     Eigen::Vector3d* truth = nullptr) {
  Scene s;
  s.room(12, 12, 2.5);
  s.box({-3.0, -3.0, 0.125}, {1.7, 0.4, 0.25}, rot_zy(0.3, 0));  // bench-like box
  bench_on_legs(s, {-3.0, 3.0}, -0.5, 1.7, 0.4, 0.3);            // low bench on legs
  lying_cylinder(s, {3.0, -3.0}, 1.1, 1.8, 0.15);                // rolled carpet
  s.box({3.0, 3.0, 0.075}, {1.8, 0.6, 0.15}, rot_zy(-0.2, 0));   // sofa seat cushions in a row
  s.box({3.4, 1.6, 0.09}, {0.6, 0.6, 0.18}, rot_zy(0.4, 0));     // one sofa cushion
  lying_cylinder(s, {-0.5, -3.8}, 0.2, 0.6, 0.15);               // duffel bag
  if (with_dummy) {
    const auto t = s.dummy({0.3, 0.4, 0.0}, 2.3);
    if (truth) *truth = t;
  }
  for (auto c : {Eigen::Vector2d(-3, -3), {-3, 3}, {3, -3}, {3, 3}, {0, 0}})
    for (const auto& v : ring(c, 1.8)) views.push_back(v);
  return s;
}

}  // namespace

TEST(GroundTargetDetector, LookAlikesAreNotTargetsButTheBoxTestAloneTakesThem) {
  std::vector<Eigen::Vector3d> views;
  const Scene s = lookalike_room(views, false);
  const auto r = map_and_detect_q(s, views);
  EXPECT_TRUE(r.detections.empty()) << describe(r);
  EXPECT_GE(r.rejected_shape + r.rejected_under, 3u)
      << describe(r);  // bench, carpet, cushions at least
  // The finding: the bounding-box test alone confirms the bench and the carpet.
  DetectorConfig box_only;
  box_only.shape_test = false;
  const auto b = map_and_detect_q(s, views, box_only);
  EXPECT_GE(b.detections.size(), 2u) << describe(b);
}

TEST(GroundTargetDetector, DummyAmongLookAlikesIsTheOnlyTarget) {
  std::vector<Eigen::Vector3d> views;
  Eigen::Vector3d truth;
  const Scene s = lookalike_room(views, true, &truth);
  const auto r = map_and_detect_q(s, views);
  ASSERT_EQ(r.detections.size(), 1u) << describe(r);
  EXPECT_LT((r.detections[0].position - truth).norm(), 0.2) << describe(r);
  EXPECT_GE(r.detections[0].shape.cue_count(), 2) << describe(r);
  EXPECT_FALSE(r.detections[0].cells.empty());
}

TEST(GroundTargetDetector, BodyTouchingABoxIsStillABody) {
  // A 0.5 m crate against the torso and a 0.45 m box against the legs: one cluster, too big and
  // too high for a person, split at the height discontinuity.
  for (double yaw : {0.0, 0.9}) {
    Scene s;
    s.room(10, 10, 2.5);
    const Eigen::Matrix3d R = rot_zy(yaw, 0);
    const Eigen::Vector3d base(0.5, 0.2, 0.0);
    const Eigen::Vector3d truth = s.dummy(base, yaw);
    s.box(base + R * Eigen::Vector3d(0.3, 0.225 + 0.3, 0.25), {0.6, 0.6, 0.5},
          R);  // crate at the torso
    s.box(base + R * Eigen::Vector3d(-0.5, -0.16 - 0.25, 0.225), {1.0, 0.5, 0.45},
          R);  // box along the legs
    const auto r = map_and_detect_q(s, ring({0.5, 0.2}, 2.2));
    ASSERT_EQ(r.detections.size(), 1u) << "yaw " << yaw << ": " << describe(r);
    EXPECT_TRUE(r.detections[0].split) << describe(r);
    EXPECT_LT((r.detections[0].position - truth).head<2>().norm(), 0.25) << describe(r);
    DetectorConfig no_split;
    no_split.peel_min = 10.0;  // no level to peel at: the old behaviour
    EXPECT_TRUE(map_and_detect_q(s, ring({0.5, 0.2}, 2.2), no_split).detections.empty());
  }
}

TEST(GroundTargetDetector, DummyHiddenBehindABoxIsFound) {
  // A 1 m high crate along one side of the dummy: it is seen from the other side only.
  Scene s;
  s.room(10, 10, 2.5);
  const Eigen::Vector3d truth = s.dummy({0.0, 0.0, 0.0}, 0.0);
  s.box({0.0, -0.75, 0.5}, {2.4, 0.4, 1.0});
  // Two views behind the crate see nothing of it; two from the open side do.
  std::vector<Eigen::Vector3d> views{
      {0.0, -2.5, 0.3}, {-1.8, -2.2, 0.3}, {1.8, 2.2, 0.3}, {-1.5, 2.0, 0.3}};
  const auto r = map_and_detect_q(s, views);
  ASSERT_EQ(r.detections.size(), 1u) << describe(r);
  EXPECT_LT((r.detections[0].position - truth).head<2>().norm(), 0.25) << describe(r);
}

TEST(GroundTargetDetector, BodyEvidenceCuesOfTheDummyAndABench) {
  // The cue values themselves, so a change of the model shows which cue moved.
  Scene s;
  s.room(10, 10, 2.5);
  s.dummy({-1.5, 0.0, 0.0}, 0.0);
  s.box({1.5, 0.0, 0.125}, {1.7, 0.4, 0.25});
  std::vector<Eigen::Vector3d> views = ring({-1.5, 0.0}, 2.0);
  for (const auto& v : ring({1.5, 0.0}, 2.0)) views.push_back(v);
  DetectorConfig cfg;
  cfg.shape.min_cues = 0;  // report both, decide nothing
  const auto r = map_and_detect_q(s, views, cfg);
  ASSERT_EQ(r.detections.size(), 2u) << describe(r);
  const auto& body = r.detections[0].position.x() < 0 ? r.detections[0] : r.detections[1];
  const auto& bench = r.detections[0].position.x() < 0 ? r.detections[1] : r.detections[0];
  // The head end is narrow, the bench's ends are as wide as its middle. (The bench's top lies on
  // a voxel boundary, 0.25 m: with voxel-centre heights its cues A and C pass or fail by where
  // hits quantize.)
  EXPECT_LE(body.shape.end_width_ratio, 0.7);
  EXPECT_GE(body.shape.cue_count(), 2);
  EXPECT_TRUE(body.shape.cues & 2u);
  EXPECT_GT(bench.shape.end_width_ratio, 0.8);
  EXPECT_FALSE(bench.shape.cues & 2u);
  DetectorConfig strict;
  EXPECT_EQ(map_and_detect_q(s, views, strict).detections.size(), 1u);
  // With the returns' heights the bench's flat top reads flat and the dummy keeps its profile
  // (this scene's dummy: legs 0.16 m, torso 0.24 m, a 0.08 m step).
  const auto h = map_and_detect_q(s, views, cfg, 20000, true);
  ASSERT_EQ(h.detections.size(), 2u) << describe(h);
  const bool first_is_body = h.detections[0].position.x() < 0;
  const auto& hbody = h.detections[first_is_body ? 0 : 1].shape;
  const auto& hbench = h.detections[first_is_body ? 1 : 0].shape;
  EXPECT_NEAR(hbody.profile_step, 0.08, 0.03) << describe(h);
  EXPECT_GE(hbody.contrast, 0.2) << describe(h);
  EXPECT_LT(hbench.profile_step, 0.02) << describe(h);
  EXPECT_LT(hbench.contrast, 0.1) << describe(h);
  const auto t = map_and_detect_q(s, views, strict, 20000, true);
  ASSERT_EQ(t.detections.size(), 1u) << describe(t);
  EXPECT_LT(t.detections[0].position.x(), 0.0);
}

// Seen from below its top with its far side occluded (no observed width: both height cues must
// hold), a flat bench top on a voxel boundary reads one voxel higher over part of its length
// (returns a millimetre above the boundary): with voxel-centre heights that step passes the
// profile and the top cue, with the surface heights it does not; a body passes with either.
TEST(BodyShape, FlatTopOnAVoxelBoundaryPassesTheHeightCuesOnlyWithVoxelCentres) {
  const double v = 0.05;
  auto columns = [v](auto top_of) {  // along +x, 5 cm columns; top_of(x) -> {top, surface, half}
    std::vector<Column> cols;
    for (double x = 0.5 * v; x < 1.7; x += v) {
      const auto [top, surface, half_width] = top_of(x);
      for (double y = -half_width + 0.5 * v; y < half_width; y += v) {
        Column c;
        c.xy = {x, y};
        c.top = float(top);
        c.bottom = 0.125f;
        c.surface = float(surface);
        cols.push_back(c);
      }
    }
    return cols;
  };
  auto bench = columns([](double x) {  // the first 0.5 m reads one voxel higher
    return x < 0.5 ? std::tuple{0.275, 0.2502, 0.2} : std::tuple{0.225, 0.2498, 0.2};
  });
  auto body = columns([](double x) {  // legs 0.15 m, torso 0.22 m, head 0.22 m and narrow
    return x < 0.86   ? std::tuple{0.125, 0.149, 0.15}
           : x < 1.44 ? std::tuple{0.225, 0.219, 0.2}
                      : std::tuple{0.225, 0.218, 0.08};
  });
  const VoxelQuery unknown = [](const Eigen::Vector3f&) { return VoxelState::Unknown; };
  const BodyShapeConfig cfg;
  const auto with = [&](std::vector<Column> cols, bool surface) {
    if (!surface)
      for (auto& c : cols) c.surface = std::numeric_limits<float>::quiet_NaN();
    return measure_body_shape(cols, Eigen::Vector2d::UnitX(), cfg, unknown);
  };
  const auto bench_voxels = with(bench, false), bench_surface = with(bench, true);
  EXPECT_FALSE(bench_voxels.end_observed);
  EXPECT_TRUE(bench_voxels.body) << "contrast " << bench_voxels.contrast << " flat "
                                 << bench_voxels.flat_top;  // the false alarm
  EXPECT_FALSE(bench_surface.body) << "contrast " << bench_surface.contrast;
  EXPECT_LT(bench_surface.contrast, 0.01);
  const auto body_surface = with(body, true);
  EXPECT_TRUE(body_surface.body) << "contrast " << body_surface.contrast << " flat "
                                 << body_surface.flat_top;
  EXPECT_NEAR(body_surface.contrast, 0.32, 0.02);
}

TEST(GroundTargetDetector, SeatOnLegsIsVetoedByTheFreeSpaceUnderIt) {
  Scene s;
  s.room(10, 10, 2.5);
  bench_on_legs(s, {0.5, 0.0}, 0.3, 1.7, 0.45, 0.3);
  std::mt19937 rng(4);
  MapperConfig mc;
  mc.carve_rays = 0;  // carve every ray: the space under the seat is observed free
  Mapped mp(mc);
  for (const auto& v : ring({0.5, 0.0}, 2.0, 0.2))
    for (int k = 0; k < 2; ++k) mp.m.insert(s.scan(v, 20000, rng), v.cast<float>());
  DetectorConfig cfg;
  cfg.shape.min_cues = 0;  // the veto alone decides
  const auto with_map = GroundTargetDetector(cfg).detect(mp.m.occupied_centres(), mp.query());
  EXPECT_TRUE(with_map.detections.empty()) << describe(with_map);
  EXPECT_EQ(with_map.rejected_under, 1u) << describe(with_map);
  const auto without = GroundTargetDetector(cfg).detect(mp.m.occupied_centres());
  EXPECT_EQ(without.detections.size(), 1u) << describe(without);  // no free-space answer: no veto
}
