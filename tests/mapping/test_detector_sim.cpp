// Sim level: the detector on maps a simulated robot builds. The platforms as built (MID360 at
// 0.172 m on the sphere, 0.207 m on the wheeled base, 10 deg nose-down tilt) drive the loop of
// config/experiments/ground_target.yaml (1.3 m circle, 0.4 m/s) through its worlds; every
// frame goes into the mapper with the true LiDAR pose (the detector is under test here, not
// the odometry), and the detector and tracker run once per simulated second on the box around
// the robot, as in the mapping component. What must be confirmed: the world's dummy, within
// 0.3 m; what must not: anything farther than 0.75 m from it (the metrics' false_targets).
#include <gtest/gtest.h>

#include <sstream>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/target_tracker.hpp"
#include "trajectory_frames.hpp"
#include "map_query.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Drive;
using peral::mapping::testing::TrajectoryFrames;

using peral::mapping::testing::query_of;

namespace {

struct Confirmed {
  std::uint32_t id;
  double t;  ///< [s] since the start
  Detection det;
};

/// Everything one detector + tracker confirmed during a drive.
struct Detecting {
  DetectorConfig cfg;
  GroundTargetDetector detector{cfg};
  TargetTracker tracker;
  std::vector<Confirmed> confirmed;
  explicit Detecting(const DetectorConfig& c) : cfg(c), detector(c) {}
};

/// Drive `d` for `seconds`; every run in `runs` sees the same map.
Eigen::Vector3d drive(const Drive& d, double seconds, std::vector<Detecting>& runs) {
  TrajectoryFrames frames(d);
  OccupancyMapper mapper;
  const VoxelQuery query = query_of(mapper);
  double next = 1.0;
  for (;;) {
    const auto& f = frames.next();
    if (f.t > seconds) break;
    mapper.insert(f.pts, f.origin);
    if (f.t < next) continue;
    next += 1.0;
    // The component's box: 8 m around the robot (detect_radius), floor - 1 m to floor + 2.5 m.
    const Eigen::Vector3f lo(f.origin.x() - 8.0f, f.origin.y() - 8.0f, -1.0f),
        hi(f.origin.x() + 8.0f, f.origin.y() + 8.0f, 2.5f);
    const auto occupied = mapper.occupied_centres(lo, hi);
    for (auto& r : runs) {
      const auto dets = r.detector.detect(occupied, query).detections;
      const auto ev = r.tracker.update(dets, static_cast<std::int64_t>(f.t * 1e9), query);
      for (auto id : ev.confirmed) r.confirmed.push_back({id, f.t, r.tracker.find(id)->det});
    }
  }
  return frames.world().dummy->centroid;
}

std::string describe(const std::vector<Confirmed>& c, const Eigen::Vector3d& truth) {
  std::ostringstream s;
  s << "dummy at (" << truth.x() << ", " << truth.y() << "); confirmed:";
  for (const auto& x : c) {
    const auto& d = x.det;
    s << "\n  id " << x.id << " t " << x.t << " s at (" << d.position.x() << ", " << d.position.y()
      << ") " << (d.position - truth).head<2>().norm() << " m off, " << d.extent.x() << " x "
      << d.extent.y() << " x " << d.extent.z() << " cues " << d.shape.cues << " contrast "
      << d.shape.contrast << " end " << d.shape.end_width_ratio << " flat " << d.shape.flat_top
      << " observed slices " << d.shape.observed_slices << "/" << d.shape.slices
      << (d.split ? " split" : "");
  }
  return s.str();
}

struct Case {
  std::string world;
  peral::sim::PlatformKind platform;
  std::string platform_name;
  Eigen::Vector2d centre;  ///< of the loop
};

std::vector<Case> cases() {
  using K = peral::sim::PlatformKind;
  std::vector<Case> v;
  for (const auto& [kind, name] :
       {std::pair{K::Sphere, "sphere"}, {K::Wheeled, "wheeled"}, {K::StaticTilt, "static_tilt"}}) {
    v.push_back({"lookalikes", kind, name, {0.0, 0.0}});
    v.push_back({"touching", kind, name, {0.0, 0.0}});
    v.push_back({"tactical", kind, name, {3.0, 3.0}});
  }
  return v;
}

class DetectorSim : public ::testing::TestWithParam<Case> {};

}  // namespace

// The loop's look-alikes (bench box, low bench, rolled carpet, cushions, bag), touching objects
// (dummy against a crate and a box, bench against a crate) and the tactical hall (ramp,
// barriers, crates): only the dummy is confirmed. For the rolled carpet on the sphere also: the
// narrow-end cue measured on every slice (as if its occluded far side had been seen) confirms it
// -- the false alarm this test guards against.
TEST_P(DetectorSim, OnlyTheDummyIsConfirmed) {
  const Case& c = GetParam();
  Drive d;
  d.world = c.world;
  d.platform = c.platform;
  d.start = {c.centre.x(), c.centre.y() - 1.3, 0.0};
  d.waypoints = peral::mapping::testing::circle(c.centre, 1.3, 16);
  d.speed = 0.4;
  DetectorConfig unobserved;
  unobserved.shape.observed_widths = false;
  std::vector<Detecting> runs{Detecting(DetectorConfig{}), Detecting(unobserved)};
  const Eigen::Vector3d truth = drive(d, 24.0, runs);
  const auto& got = runs[0].confirmed;
  std::size_t near = 0;
  for (const auto& x : got) {
    const double off = (x.det.position - truth).head<2>().norm();
    if (off <= 0.75) {
      ++near;
      EXPECT_LT(off, 0.3) << describe(got, truth);
    }
  }
  EXPECT_EQ(near, 1u) << describe(got, truth);
  // Known false alarm (DETECTOR.md "Not covered"): on the sphere the bench box (0.25 m, above the
  // LiDAR) is seen from one side only, its widths unobserved, and its flat top straddles a voxel
  // boundary: a one-voxel height step passes the profile and top cues. It must stay the only one.
  std::size_t known = 0;
  if (c.world == "touching" && c.platform == peral::sim::PlatformKind::Sphere)
    for (const auto& x : got)
      known += (x.det.position.head<2>() - Eigen::Vector2d(-2.3, 0.0)).norm() < 0.75 ? 1 : 0;
  EXPECT_EQ(got.size(), near + known) << "false alarms: " << describe(got, truth);
  if (c.world == "lookalikes" && c.platform == peral::sim::PlatformKind::Sphere) {
    const Eigen::Vector2d carpet(-0.6, -2.5);
    bool carpet_taken = false;
    for (const auto& x : runs[1].confirmed)
      carpet_taken |= (x.det.position.head<2>() - carpet).norm() < 0.75;
    EXPECT_TRUE(carpet_taken) << "unobserved widths: " << describe(runs[1].confirmed, truth);
  }
}

INSTANTIATE_TEST_SUITE_P(GroundTargetLoop, DetectorSim, ::testing::ValuesIn(cases()),
                         [](const auto& info) {
                           return info.param.world + "_" + info.param.platform_name;
                         });
