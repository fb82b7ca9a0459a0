// Sim level: the detector on maps a simulated robot builds. The platforms as built (MID360 at
// 0.172 m on the sphere, 0.207 m on the wheeled base, 10 deg nose-down tilt) drive the loop of
// config/experiments/ground_target.yaml (1.3 m circle, 0.4 m/s) through its worlds; every
// frame goes into the mapper with the true LiDAR pose (the detector is under test here, not
// the odometry) and into the returns' heights (ReturnHeights), and the detector and tracker run
// once per simulated second on the box around the robot, as in the mapping component. What must be
// confirmed: the world's dummy, within 0.3 m; what must not: anything farther than 0.75 m from it
// (the metrics' false_targets).
#include <gtest/gtest.h>

#include <sstream>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/return_heights.hpp"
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
  bool heights{true};  ///< surface heights from the returns (false: voxel centres)
  GroundTargetDetector detector{cfg};
  TargetTracker tracker;
  std::vector<Confirmed> confirmed;
  explicit Detecting(const DetectorConfig& c, bool h = true) : cfg(c), heights(h), detector(c) {}
};

/// Drive `d` for `seconds`; every run in `runs` sees the same map.
Eigen::Vector3d drive(const Drive& d, double seconds, std::vector<Detecting>& runs) {
  TrajectoryFrames frames(d);
  OccupancyMapper mapper;
  ReturnHeights heights;  // fed and pruned as the mapping component does
  std::uint64_t cursor = 0;
  const VoxelQuery query = query_of(mapper);
  double next = 1.0;
  for (;;) {
    const auto& f = frames.next();
    if (f.t > seconds) break;
    mapper.insert(f.pts, f.origin);
    heights.add(f.pts, f.origin);
    if (f.t < next) continue;
    next += 1.0;
    const auto batch = mapper.changes_since(cursor);
    cursor = batch.next;
    heights.forget_freed(batch.changes);
    // The component's box: 8 m around the robot (detect_radius), floor - 1 m to floor + 2.5 m.
    const Eigen::Vector3f lo(f.origin.x() - 8.0f, f.origin.y() - 8.0f, -1.0f),
        hi(f.origin.x() + 8.0f, f.origin.y() + 8.0f, 2.5f);
    const auto occupied = mapper.occupied_centres(lo, hi);
    for (auto& r : runs) {
      const auto dets =
          r.detector.detect(occupied, query, r.heights ? &heights : nullptr).detections;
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

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.world << " world, " << c.platform_name;
}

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
// barriers, crates): only the dummy is confirmed. Two regressions are also shown to be caught:
// - the rolled carpet on the sphere: the narrow-end cue measured on every slice (as if its
//   occluded far side had been seen) confirms it, with voxel-centre heights (with the returns'
//   heights its top reads flat and it fails the other cues as well);
// - the bench box (0.25 m, a flat top on a voxel boundary, seen from below it) on the sphere in
//   the touching room: with voxel-centre heights instead of the returns' heights, a one-voxel
//   step along it passes the profile and top cues, and it is confirmed.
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
  // Each regression alone (the other fix still on would also reject the carpet).
  std::vector<Detecting> runs{Detecting(DetectorConfig{}), Detecting(unobserved, false),
                              Detecting(DetectorConfig{}, false)};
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
  EXPECT_EQ(got.size(), near) << "false alarms: " << describe(got, truth);
  auto taken = [](const std::vector<Confirmed>& v, const Eigen::Vector2d& at) {
    bool t = false;
    for (const auto& x : v) t |= (x.det.position.head<2>() - at).norm() < 0.75;
    return t;
  };
  if (c.world == "lookalikes" && c.platform == peral::sim::PlatformKind::Sphere) {
    EXPECT_TRUE(taken(runs[1].confirmed, {-0.6, -2.5}))
        << "unobserved widths: " << describe(runs[1].confirmed, truth);
  }
  if (c.world == "touching" && c.platform == peral::sim::PlatformKind::Sphere) {
    EXPECT_TRUE(taken(runs[2].confirmed, {-2.3, 0.0}))
        << "voxel-centre heights: " << describe(runs[2].confirmed, truth);
  }
}

INSTANTIATE_TEST_SUITE_P(GroundTargetLoop, DetectorSim, ::testing::ValuesIn(cases()),
                         [](const auto& p) { return p.param.world + "_" + p.param.platform_name; });
