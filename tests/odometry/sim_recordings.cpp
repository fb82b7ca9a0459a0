#include "sim_recordings.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "peral/sim/simulator.hpp"

namespace peral::odometry::test {
namespace {

// Wheel speeds [rad/s] for forward speed v [m/s] and yaw rate w [rad/s] (sphere kinematics:
// v = r/2 (uL + uR), w = r/d (uR - uL)).
std::pair<double, double> wheels(const sim::SphereConfig& c, double v, double w) {
  const double mean = v / c.wheel_radius, diff = w * c.wheel_track / c.wheel_radius;
  return {mean - diff / 2, mean + diff / 2};
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// Excitation: bounded, non-periodic (incommensurate frequencies) forward-speed term, +-0.12 m/s.
double excitation(double tt) {
  return 0.12 * (0.5 * std::sin(2 * M_PI * 0.9 * tt) + 0.3 * std::sin(2 * M_PI * 1.7 * tt + 1.0) +
                 0.2 * std::sin(2 * M_PI * 2.9 * tt + 2.0));
}

double wrap(double a) {
  return std::remainder(a, 2 * M_PI);
}

// Figure-8 of two tangent circles through the start point (heading = start yaw): first the
// left circle counter-clockwise, then the right one clockwise. u = arc length.
Eigen::Vector2d figure8(const Scenario& s, double u) {
  const double R = s.radius, lap = 2 * M_PI * R;
  u = std::fmod(std::fmod(u, 2 * lap) + 2 * lap, 2 * lap);
  const Eigen::Vector2d T(s.start_x, s.start_y), h(std::cos(s.start_yaw), std::sin(s.start_yaw)),
      n(-h.y(), h.x());
  if (u < lap) {  // centre on the left, angle from the centre to T is -n
    const double a = u / R;
    return T + R * n - R * (std::cos(a) * n - std::sin(a) * h);
  }
  const double a = (u - lap) / R;  // centre on the right
  return T - R * n + R * (std::cos(a) * n + std::sin(a) * h);
}

// Tracks the scenario path from the true pose (pure pursuit / line following), like the
// controller does from odometry; 1 s at rest first (IMU initialisation) and a 1 s speed ramp.
class PathFollower {
 public:
  explicit PathFollower(const Scenario& s) : s_(s) {}
  std::pair<double, double> command(double t, const Eigen::Vector2d& p, double yaw) {
    const double t0 = 1.0;
    if (t < t0) return {0, 0};
    const double tt = t - t0, ramp = smoothstep(tt);
    double v = s_.speed, w = 0;
    if (s_.path == "figure8") {
      double best = 1e9, best_u = u_;
      for (double du = -0.2; du <= 0.5; du += 0.01) {
        const double d = (figure8(s_, u_ + du) - p).norm();
        if (d < best) best = d, best_u = u_ + du;
      }
      u_ = best_u;
      const double L = 0.35;
      const Eigen::Vector2d g = figure8(s_, u_ + L) - p;
      const double alpha = wrap(std::atan2(g.y(), g.x()) - yaw);
      w = 2 * v * std::sin(alpha) / std::max(0.1, g.norm());
    } else {  // out_and_back along the start line
      const Eigen::Vector2d h(std::cos(s_.start_yaw), std::sin(s_.start_yaw));
      const double along = (p - Eigen::Vector2d(s_.start_x, s_.start_y)).dot(h);
      const double lateral =
          (p - Eigen::Vector2d(s_.start_x, s_.start_y)).dot(Eigen::Vector2d(-h.y(), h.x()));
      const double ref = phase_ == 0 ? s_.start_yaw : s_.start_yaw + M_PI;
      if (phase_ == 0 && along >= s_.length) phase_ = 1;
      if (phase_ == 1) {
        v = 0;
        w = 0.6;
        if (std::abs(wrap(ref - yaw)) < 0.03) phase_ = 2;
      } else if (phase_ == 2 && along <= 0.0) {
        phase_ = 3;
      }
      if (phase_ == 3) v = 0, w = 0;
      if (phase_ == 0 || phase_ == 2) {
        const double sign = phase_ == 0 ? 1.0 : -1.0;
        w = 1.5 * wrap(ref - yaw) - 1.0 * sign * lateral;
      }
    }
    if (s_.excitation && v > 0) v += excitation(tt);
    return {v * ramp, w * (s_.path == "figure8" ? ramp : 1.0)};
  }

 private:
  const Scenario& s_;
  double u_{0};
  int phase_{0};
};

void append(Recording& dst, const Recording& src) {
  dst.imu.insert(dst.imu.end(), src.imu.begin(), src.imu.end());
  dst.truth.insert(dst.truth.end(), src.truth.begin(), src.truth.end());
  dst.frames.insert(dst.frames.end(), src.frames.begin(), src.frames.end());
}

}  // namespace

Scenario scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  if (name == "lab_fig8_imu_mounted") {
    s = scenario("lab_fig8_exc_on");
    s.name = name;
    s.duration = 30;
    s.imu_lever_arm = Eigen::Vector3d(0.011, 0.02329, -0.04412);  // MID360 user manual v1.0 p. 12
    s.imu_rpy = Eigen::Vector3d(0, 10 * M_PI / 180, M_PI / 2);
    s.imu_time_offset = 0.003;
    return s;
  }
  if (name == "lab_fig8_exc_on" || name == "lab_fig8_exc_off" || name == "lab_10min") {
    // Tangent point at (-2.2, -1.0) heading +y: circles centred (-2.95, -1.0) and (-1.45, -1.0)
    // clear the furniture of config/worlds/lab.yaml.
    s.world = "lab";
    s.path = "figure8";
    s.duration = name == "lab_10min" ? 600 : 60;
    s.excitation = name != "lab_fig8_exc_off";
    s.start_x = -2.2, s.start_y = -1.0, s.start_yaw = M_PI / 2;
  } else if (name == "corridor_40m") {
    s.world = "corridor";
    s.path = "out_and_back";
    s.length = 20;
    s.excitation = true;
    s.start_x = 2.0, s.start_y = 0.0, s.start_yaw = 0;
    s.duration = 1 + 1 + 2 * s.length / s.speed + M_PI / 0.6 + 4;
  } else {
    throw std::runtime_error("unknown odometry scenario '" + name +
                             "' (known: lab_fig8_exc_on, lab_fig8_exc_off, lab_10min, "
                             "corridor_40m, lab_fig8_imu_mounted)");
  }
  return s;
}

Recording simulate(const Scenario& s, std::uint64_t seed, bool keep,
                   const std::function<void(const Recording&)>& sink) {
  const std::string path = sim::World::resolve(s.world);
  if (path.empty()) throw std::runtime_error("world '" + s.world + "' not found");
  const sim::World world = sim::World::load(path);
  sim::SimConfig cfg;
  cfg.start = sim::Pose2D{s.start_x, s.start_y, s.start_yaw};
  cfg.lidar.points_per_second = s.lidar_points_per_second;
  cfg.imu.lever_arm = s.imu_lever_arm;
  cfg.imu.rpy = s.imu_rpy;
  cfg.imu.time_offset = s.imu_time_offset;
  sim::Simulator simu(world, cfg, seed);
  Recording rec;
  rec.name = s.name;
  rec.initial_lidar = simu.truth().lidar;
  sim::SimOutput out;
  const double dt = 0.01;
  PathFollower follow(s);
  for (int k = 1; k * dt <= s.duration + 1e-9; ++k) {
    const auto& st = simu.truth();
    const double yaw = std::atan2(st.robot.rotation()(1, 0), st.robot.rotation()(0, 0));
    const auto [v, w] = follow.command((k - 1) * dt, st.robot.translation().head<2>(), yaw);
    const auto [l, r] = wheels(cfg.platform.sphere, v, w);
    simu.set_wheels(l, r);
    out.clear();
    simu.advance_to(k * dt, out);
    Recording chunk;
    for (const auto& m : out.imu) chunk.imu.push_back({m.t, m.gyro, m.accel});
    for (const auto& g : out.truth)
      chunk.truth.push_back({g.t, g.state.lidar, g.state.robot.translation()});
    for (const auto& f : out.frames) {
      LidarFrame lf;
      lf.stamp = f.stamp;
      lf.points.reserve(f.points.size());
      for (const auto& p : f.points)
        lf.points.push_back({Eigen::Vector3f(p.x, p.y, p.z), p.t, p.intensity});
      chunk.frames.push_back(std::move(lf));
    }
    if (sink) sink(chunk);
    if (keep) append(rec, chunk);
  }
  return rec;
}

Recording cached_recording(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PERAL_BIN_DIR) / ".." / "odometry_recordings";
  const fs::path file = dir / (name + ".rec");
  if (fs::exists(file)) {
    try {
      return Recording::load(file.string());
    } catch (const std::exception&) {
      // Stale or partial file (format change, interrupted write): regenerate below.
    }
  }
  fs::create_directories(dir);
  Recording rec = simulate(scenario(name), 1);
  // Tests run as parallel processes: write privately, then rename atomically (same content).
  const fs::path tmp = file.string() + "." + std::to_string(::getpid()) + ".tmp";
  rec.save(tmp.string());
  fs::rename(tmp, file);
  return rec;
}

}  // namespace peral::odometry::test
