#include "synthetic_world.hpp"

#include <cmath>

#include "peral/odometry/so3.hpp"

namespace peral::odometry::test {

SyntheticWorld::SyntheticWorld() {
  obstacles.push_back({{1.5, 1.5, 0}, {2.7, 2.3, 0.75}});     // desk
  obstacles.push_back({{-3.5, -3.9, 0}, {-2.0, -3.0, 1.8}});  // cabinet
  obstacles.push_back({{-1.0, 2.8, 0}, {0.2, 4.0, 1.0}});     // box
  obstacles.push_back({{3.5, -2.5, 0}, {3.9, -2.1, 2.2}});    // pillar
  obstacles.push_back({{-4.5, 0.5, 0}, {-4.1, 0.9, 0.4}});    // low crate
}

SyntheticWorld SyntheticWorld::corridor() {
  SyntheticWorld w;
  w.room = {{-80, -1, 0}, {80, 1, 2.5}};
  w.obstacles.clear();
  return w;
}

SyntheticWorld SyntheticWorld::floor_ceiling() {
  SyntheticWorld w;
  w.room = {{-1e4, -1e4, 0}, {1e4, 1e4, 2.5}};
  w.obstacles.clear();
  return w;
}

double SyntheticWorld::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  double best = 1e18;
  // Exit of the room interior.
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) continue;
    const double s = ((d[a] > 0 ? room.hi[a] : room.lo[a]) - o[a]) / d[a];
    if (s > 0) best = std::min(best, s);
  }
  // Entry into solid boxes (slab method).
  for (const auto& b : obstacles) {
    double t0 = -1e18, t1 = 1e18;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < b.lo[a] || o[a] > b.hi[a]) miss = true;
        continue;
      }
      double s0 = (b.lo[a] - o[a]) / d[a], s1 = (b.hi[a] - o[a]) / d[a];
      if (s0 > s1) std::swap(s0, s1);
      t0 = std::max(t0, s0);
      t1 = std::min(t1, s1);
    }
    if (!miss && t0 <= t1 && t0 > 0) best = std::min(best, t0);
  }
  return best < 1e17 ? best : -1;
}

ImuSample imu_at(const Trajectory& traj, double t, const Eigen::Vector3d& g) {
  const double h = 1e-3;
  const Pose a = traj(t - h), b = traj(t), c = traj(t + h);
  ImuSample s;
  s.t = t;
  s.gyro = so3_log(a.R.transpose() * c.R) / (2 * h);
  const Eigen::Vector3d acc_w = (a.p - 2 * b.p + c.p) / (h * h);
  s.acc = b.R.transpose() * (acc_w - g);
  return s;
}

LidarFrame make_frame(const SyntheticWorld& w, const Trajectory& traj, double t0,
                      const FrameOptions& o, std::mt19937& rng) {
  LidarFrame f;
  f.stamp = t0;
  std::uniform_real_distribution<double> az(0, 2 * M_PI), u(0, 1);
  std::normal_distribution<double> noise(0, 1);
  const double e_lo = -7 * M_PI / 180, e_hi = 52 * M_PI / 180;
  f.points.reserve(static_cast<std::size_t>(o.points));
  for (int i = 0; i < o.points; ++i) {
    const double t = o.period * i / o.points;
    const double el = std::asin(std::sin(e_lo) + u(rng) * (std::sin(e_hi) - std::sin(e_lo)));
    const double a = az(rng);
    const Eigen::Vector3d d(std::cos(el) * std::cos(a), std::cos(el) * std::sin(a), std::sin(el));
    const Pose P = traj(t0 + t);
    double r = w.cast(P.p, P.R * d);
    if (r < o.min_range || r > o.max_range) continue;
    r += o.range_noise * noise(rng);
    f.points.push_back({(d * r).cast<float>(), static_cast<float>(t), 1.0f});
  }
  return f;
}

Trajectory wobbly_figure8(double rest, double speed_scale, double wobble) {
  return [=](double t) {
    // Smooth start from rest: u' = 1 - exp(-(t - rest)) ramps the speed up from zero.
    const double s = std::max(0.0, t - rest);
    const double u = speed_scale * (s - (1 - std::exp(-s)));
    const double ramp = 1 - std::exp(-s);
    const double om = 0.35;
    Pose P;
    P.p = Eigen::Vector3d(2.2 * std::sin(om * u), 1.4 * std::sin(2 * om * u),
                          0.3 + 0.02 * std::sin(1.3 * u));
    const double yaw = 0.9 * std::sin(0.4 * u);
    const double pitch = wobble * ramp * 0.12 * std::sin(2 * M_PI * 1.1 * s);
    const double roll = wobble * ramp * 0.06 * std::sin(2 * M_PI * 0.7 * s + 0.5);
    P.R = rpy_to_rot(roll, pitch, yaw);
    return P;
  };
}

Trajectory straight_run(double x0, double speed, double rest) {
  return [=](double t) {
    const double s = std::max(0.0, t - rest);
    const double u = s - (1 - std::exp(-s));  // speed ramps up from zero
    const double ramp = 1 - std::exp(-s);
    Pose P;
    P.p = Eigen::Vector3d(x0 + speed * u, 0.15 * std::sin(0.4 * u), 0.3);
    const double yaw = 0.06 * std::cos(0.4 * u) * ramp;
    const double pitch = ramp * 0.12 * std::sin(2 * M_PI * 1.1 * s);
    const double roll = ramp * 0.06 * std::sin(2 * M_PI * 0.7 * s + 0.5);
    P.R = rpy_to_rot(roll, pitch, yaw);
    return P;
  };
}

}  // namespace peral::odometry::test
