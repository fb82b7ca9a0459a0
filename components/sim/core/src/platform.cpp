#include "peral/sim/platform.hpp"

#include <cmath>

namespace peral::sim {

bool parse_platform_kind(const std::string& s, PlatformKind& out) {
  if (s == "sphere") out = PlatformKind::Sphere;
  else if (s == "wheeled") out = PlatformKind::Wheeled;
  else if (s == "static_tilt") out = PlatformKind::StaticTilt;
  else if (s == "rotating") out = PlatformKind::Rotating;
  else return false;
  return true;
}

Platform::Platform(PlatformConfig cfg, const Pose2D& start, Rng rng)
    : cfg_(cfg), sphere_(cfg.sphere), base_(cfg.base), rng_(rng) {
  sphere_.state().x = base_.x = start.x;
  sphere_.state().y = base_.y = start.y;
  sphere_.state().yaw = base_.yaw = start.yaw;
  for (double& p : vib_phase_) p = 2 * M_PI * rng_.uniform();
  if (cfg_.rotate_axis.norm() < 1e-9) cfg_.rotate_axis = Eigen::Vector3d::UnitX();
  cfg_.rotate_axis.normalize();
  update_state(0.0, GroundSample{});
}

void Platform::place(const GroundQuery& ground) {
  const bool sphere = cfg_.kind == PlatformKind::Sphere;
  if (ground)
    update_state(0.0, sphere ? ground(sphere_.state().x, sphere_.state().y, sphere_.state().yaw)
                             : ground(base_.x, base_.y, base_.yaw));
}

void Platform::set_wheels(double left, double right) {
  sphere_.set_command(left, right);
  base_.set_command(left, right);
}

void Platform::step(double t, double dt, const GroundQuery& ground, const ClearanceQuery& clearance) {
  const bool sphere = cfg_.kind == PlatformKind::Sphere;
  const double x = sphere ? sphere_.state().x : base_.x, y = sphere ? sphere_.state().y : base_.y;
  const double yaw = sphere ? sphere_.state().yaw : base_.yaw;
  const GroundSample g = ground ? ground(x, y, yaw) : GroundSample{};
  // Obstacles: stop translating when the body would move into something (no bouncing).
  const double v = sphere ? sphere_.config().shell_radius * sphere_.state().phi_dot : base_.speed();
  bool blocked = false;
  if (clearance && std::abs(v) > 1e-4) {
    const double radius = sphere ? sphere_.config().shell_radius : 0.15;
    const double dir = v > 0 ? yaw : yaw + M_PI;
    blocked = clearance(st_.robot.translation(), dir) < radius + 0.01;
    if (blocked) sphere ? sphere_.block_rolling() : base_.block();
  }
  if (sphere) sphere_.step(dt, g.slope);
  else base_.step(dt, g.slope);
  if (blocked) {  // no creeping into the obstacle while the drive pushes
    if (sphere) {
      sphere_.state().x = x;
      sphere_.state().y = y;
      sphere_.block_rolling();
    } else {
      base_.x = x;
      base_.y = y;
      base_.block();
    }
  }
  const double xn = sphere ? sphere_.state().x : base_.x, yn = sphere ? sphere_.state().y : base_.y;
  update_state(t, ground ? ground(xn, yn, sphere ? sphere_.state().yaw : base_.yaw) : GroundSample{});
}

void Platform::update_state(double t, const GroundSample& g) {
  auto Ry = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()); };
  auto Rx = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()); };
  PlatformState& s = st_;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();  // unit/chassis attitude in the robot frame
  if (cfg_.kind == PlatformKind::Sphere) {
    const SphereState& q = sphere_.state();
    const double R = sphere_.config().shell_radius;
    s.robot = Eigen::Translation3d(q.x, q.y, g.height + R / std::cos(g.slope)) *
              Eigen::AngleAxisd(q.yaw, Eigen::Vector3d::UnitZ());
    // theta > 0 swings the COM forward, i.e. rotates the unit nose-up: pitch (about +y) = -theta.
    mount.linear() = (Ry(-q.theta) * Rx(q.psi)).toRotationMatrix();
    s.unit_pitch = -q.theta;
    s.unit_roll = q.psi;
    s.speed = R * q.phi_dot * std::cos(g.slope);
    s.yaw_rate = sphere_.yaw_rate();
    s.wheel_left = sphere_.wheel_left();
    s.wheel_right = sphere_.wheel_right();
    s.motor_power = sphere_.motor_power();
    s.distance = R * q.phi;
  } else {
    s.robot = Eigen::Translation3d(base_.x, base_.y, g.height + cfg_.base_height) *
              Eigen::AngleAxisd(base_.yaw, Eigen::Vector3d::UnitZ());
    // Chassis follows the ground incline; small speed-proportional vibration (two tones + jitter).
    const double amp = cfg_.vibration * std::min(1.0, std::abs(base_.speed()) / 0.5);
    const double vp = amp * (std::sin(2 * M_PI * 17.0 * t + vib_phase_[0]) + 0.5 * std::sin(2 * M_PI * 31.0 * t + vib_phase_[1]));
    const double vr = amp * (std::sin(2 * M_PI * 13.0 * t + vib_phase_[2]) + 0.5 * std::sin(2 * M_PI * 29.0 * t + vib_phase_[3]));
    mount.linear() = (Ry(-g.slope + vp) * Rx(vr)).toRotationMatrix();
    s.unit_pitch = -g.slope + vp;
    s.unit_roll = vr;
    s.speed = base_.speed() * std::cos(g.slope);
    s.yaw_rate = base_.yaw_rate();
    s.wheel_left = base_.wheel_left();
    s.wheel_right = base_.wheel_right();
    s.motor_power = base_.motor_power();
    s.distance = base_.distance;
  }
  Eigen::Isometry3d lidar_in_mount = Eigen::Isometry3d::Identity();
  lidar_in_mount.translation() = cfg_.lidar_offset;
  if (cfg_.kind == PlatformKind::StaticTilt) lidar_in_mount.linear() = Ry(cfg_.tilt_deg * M_PI / 180.0).toRotationMatrix();
  const Eigen::Isometry3d fixed_lidar = s.robot * mount * lidar_in_mount;  // LiDAR frame before any spin
  s.mount_angle = 0;
  if (cfg_.kind == PlatformKind::Rotating) {
    // Deterministic encoder angle: rotate_rate * t (t = sim time, 0 at start).
    s.mount_angle = cfg_.rotate_rate * t;
    s.lidar = fixed_lidar * Eigen::AngleAxisd(s.mount_angle, cfg_.rotate_axis);
    s.imu = fixed_lidar;  // IMU on the base, at the pivot of the spin
  } else {
    s.lidar = s.imu = fixed_lidar;
  }
}

}  // namespace peral::sim
