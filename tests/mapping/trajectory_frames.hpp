#pragma once
// A real drive through a simulated world for the mapping benchmarks: the simulator's sphere
// follows a waypoint tour (pure pursuit on its true pose, 0.5 m/s) for as long as asked, and
// every MID360 frame is turned into world-frame points with the true LiDAR pose at each
// point's emission time (1 kHz truth) plus the LiDAR position at frame end as the ray origin,
// which is what the mapping component gets from the odometry. Benchmarks and tests only (the
// detector's sim-level tests drive a `Drive`: any world, platform, start and waypoint loop):
// nothing on the robot reads ground truth.
#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "peral/sim/platform_specs.hpp"
#include "peral/sim/simulator.hpp"

namespace peral::mapping::testing {

/// A drive through a world: platform as built (sim::platform_defaults), waypoints followed in a
/// loop at `speed` (slower in sharp turns), 10 ms control steps.
struct Drive {
  std::string world{"tactical"};
  sim::PlatformKind platform{sim::PlatformKind::Sphere};
  sim::Pose2D start;
  std::vector<Eigen::Vector2d> waypoints;
  double speed{0.5};  ///< [m/s]
  std::uint64_t seed{1};
};

/// `n` waypoints on a circle (counter-clockwise from angle `from` [rad]).
inline std::vector<Eigen::Vector2d> circle(const Eigen::Vector2d& centre, double radius, int n,
                                           double from = -M_PI / 2) {
  std::vector<Eigen::Vector2d> w;
  for (int i = 1; i <= n; ++i) {
    const double a = from + 2 * M_PI * i / n;
    w.push_back(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return w;
}

struct WorldFrame {
  std::vector<Eigen::Vector3f> pts;
  Eigen::Vector3f origin;
  double t{0};  ///< [s] frame end
};

class TrajectoryFrames {
 public:
  /// Tactical hall tour: along the south strip, past the ramp, around the barriers, by the dummy.
  explicit TrajectoryFrames(const Drive& d)
      : world_(sim::World::load(sim::World::resolve(d.world))),
        sim_(world_, config(d), d.seed),
        waypoints_(d.waypoints),
        speed_(d.speed) {}

  explicit TrajectoryFrames(const std::string& world = "tactical", std::uint64_t seed = 1)
      : world_(sim::World::load(sim::World::resolve(world))), sim_(world_, config(), seed) {
    waypoints_ = {{-6.5, -2.5}, {-5.5, -0.5}, {-1.0, -0.5}, {-1.0, 1.5},  {-4.0, 1.8},
                  {-4.0, 5.0},  {0.0, 5.3},   {2.0, 5.4},   {2.0, 1.0},   {2.0, 0.0},
                  {7.0, 0.0},   {7.0, -2.3},  {3.0, -2.3},  {-2.5, -2.3}, {-6.5, -3.0}};
  }

  /// Next frame (blocks until the simulator produced it). Never ends: the tour repeats.
  const WorldFrame& next() {
    while (pending_.empty()) step();
    frame_ = std::move(pending_.front());
    pending_.pop_front();
    return frame_;
  }
  double distance() const { return sim_.truth().distance; }  ///< [m] driven so far
  const sim::World& world() const { return world_; }

 private:
  static sim::SimConfig config() {
    sim::SimConfig c;
    c.start = sim::Pose2D{-6.5, -4.5, M_PI / 2};
    c.ground_truth_rate = 1000.0;
    return c;
  }
  static sim::SimConfig config(const Drive& d) {
    sim::SimConfig c;
    c.platform = sim::platform_defaults(d.platform);
    c.start = d.start;
    c.ground_truth_rate = 1000.0;
    return c;
  }

  void step() {
    // 10 ms control step: heading to the current waypoint, slower in sharp turns.
    const auto& s = sim_.truth();
    const Eigen::Vector2d p = s.robot.translation().head<2>(), w = waypoints_[wp_];
    if ((w - p).norm() < 0.4) wp_ = (wp_ + 1) % waypoints_.size();
    const Eigen::Vector2d d = waypoints_[wp_] - p;
    const Eigen::Vector3d fwd = s.robot.linear().col(0);
    const double err =
        std::remainder(std::atan2(d.y(), d.x()) - std::atan2(fwd.y(), fwd.x()), 2 * M_PI);
    const double omega = std::clamp(2.0 * err, -1.5, 1.5),
                 v = speed_ * std::max(0.2, std::cos(err));
    const double r = 0.035, track = 0.12;  // SphereConfig wheel_radius / wheel_track
    sim_.set_wheels((v - omega * track / 2) / r, (v + omega * track / 2) / r);
    t_ += 0.01;
    out_.clear();
    sim_.advance_to(t_, out_);
    for (const auto& g : out_.truth) truth_.push_back(g);
    while (truth_.size() > 400) truth_.pop_front();
    for (auto& f : out_.frames) pending_.push_back(to_world(f));
  }

  WorldFrame to_world(const sim::LidarFrame& f) const {
    WorldFrame w;
    w.pts.reserve(f.points.size());
    auto pose_at = [&](double t) -> const Eigen::Isometry3d& {
      const auto it = std::lower_bound(truth_.begin(), truth_.end(), t,
                                       [](const auto& g, double x) { return g.t < x; });
      return (it == truth_.end() ? truth_.back() : *it).state.lidar;
    };
    double t_end = f.stamp;
    for (const auto& p : f.points) {
      const double t = f.stamp + p.t;
      t_end = std::max(t_end, t);
      w.pts.push_back((pose_at(t) * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>());
    }
    w.origin = pose_at(t_end).translation().cast<float>();
    w.t = t_end;
    return w;
  }

  sim::World world_;
  sim::Simulator sim_;
  std::vector<Eigen::Vector2d> waypoints_;
  double speed_{0.5};  ///< [m/s]
  std::size_t wp_{0};
  double t_{0};
  sim::SimOutput out_;
  std::deque<sim::GroundTruthSample> truth_;
  std::deque<WorldFrame> pending_;
  WorldFrame frame_;
};

}  // namespace peral::mapping::testing
