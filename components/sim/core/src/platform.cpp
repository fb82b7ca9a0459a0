#include "peral/sim/platform.hpp"

#include <cmath>
#include <stdexcept>

#include "peral/sim/platform_specs.hpp"

namespace peral::sim {

bool parse_platform_kind(const std::string& s, PlatformKind& out) {
  if (s == "sphere")
    out = PlatformKind::Sphere;
  else if (s == "wheeled")
    out = PlatformKind::Wheeled;
  else if (s == "static_tilt")
    out = PlatformKind::StaticTilt;
  else if (s == "rotating")
    out = PlatformKind::Rotating;
  else
    return false;
  return true;
}

namespace {
bool is_mecanum(PlatformKind k) {
  return k == PlatformKind::Wheeled || k == PlatformKind::StaticTilt;
}
}  // namespace

Platform::Platform(PlatformConfig cfg, const Pose2D& start, Rng rng)
    : cfg_(cfg),
      sphere_(cfg.sphere),
      mecanum_(cfg.mecanum, rng.fork(11)),
      quadruped_(cfg.quadruped, rng.fork(12)),
      rng_(rng) {
  if (const std::string why = validate_platform(cfg_); !why.empty())
    throw std::invalid_argument(why);
  sphere_.state().x = mecanum_.x = quadruped_.x = start.x;
  sphere_.state().y = mecanum_.y = quadruped_.y = start.y;
  sphere_.state().yaw = mecanum_.yaw = quadruped_.yaw = start.yaw;
  for (double& p : vib_phase_) p = 2 * M_PI * rng_.uniform();
  if (cfg_.rotate_axis.norm() < 1e-9) cfg_.rotate_axis = Eigen::Vector3d::UnitX();
  cfg_.rotate_axis.normalize();
  update_state(0.0, GroundSample{});
}

void Platform::place(const GroundQuery& ground) {
  if (ground) {
    const Eigen::Vector3d p = st_.robot.translation();
    update_state(
        0.0, ground(p.x(), p.y(), std::atan2(st_.robot.linear()(1, 0), st_.robot.linear()(0, 0))));
  }
}

void Platform::set_wheels(double left, double right) {
  sphere_.set_command(left, right);
  mecanum_.set_command(left, right);
  quadruped_.set_command(left, right);
}

void Platform::step(double t, double dt, const GroundQuery& ground,
                    const ClearanceQuery& clearance) {
  const PlatformKind k = cfg_.kind;
  const bool sphere = k == PlatformKind::Sphere, mec = is_mecanum(k);
  auto pose = [&]() -> Eigen::Vector3d {
    if (sphere) return {sphere_.state().x, sphere_.state().y, sphere_.state().yaw};
    if (mec) return {mecanum_.x, mecanum_.y, mecanum_.yaw};
    return {quadruped_.x, quadruped_.y, quadruped_.yaw};
  };
  const Eigen::Vector3d p0 = pose();
  const GroundSample g = ground ? ground(p0.x(), p0.y(), p0.z()) : GroundSample{};
  // Obstacles: stop translating when the body would move into something (no bouncing).
  const double v = sphere ? sphere_.config().shell_radius * sphere_.state().phi_dot
                   : mec  ? mecanum_.speed()
                          : quadruped_.speed();
  const double radius = sphere ? sphere_.config().shell_radius
                        : mec  ? 0.13
                               : 0.33;  // half body length (mecanum 26 cm, quadruped 65 cm)
  bool blocked = false;
  if (clearance && std::abs(v) > 1e-4) {
    const double dir = v > 0 ? p0.z() : p0.z() + M_PI;
    blocked = clearance(st_.robot.translation(), dir) < radius + 0.01;
  }
  auto block = [&] {
    if (sphere)
      sphere_.block_rolling();
    else if (mec)
      mecanum_.block();
    else
      quadruped_.block();
  };
  if (blocked) block();
  if (sphere)
    sphere_.step(dt, g.slope);
  else if (mec)
    mecanum_.step(dt, g.slope);
  else
    quadruped_.step(dt, g.slope);
  if (blocked) {  // no creeping into the obstacle while the drive pushes
    if (sphere)
      sphere_.state().x = p0.x(), sphere_.state().y = p0.y();
    else if (mec)
      mecanum_.x = p0.x(), mecanum_.y = p0.y();
    else
      quadruped_.x = p0.x(), quadruped_.y = p0.y();
    block();
  }
  const Eigen::Vector3d p1 = pose();
  update_state(t, ground ? ground(p1.x(), p1.y(), p1.z()) : GroundSample{});
}

void Platform::update_state(double t, const GroundSample& g) {
  auto Ry = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()); };
  auto Rx = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()); };
  PlatformState& s = st_;
  auto copy_base = [&](const auto& b) {  // mecanum and quadruped report the same way
    s.speed = b.speed() * std::cos(g.slope);
    s.yaw_rate = b.yaw_rate();
    s.wheel_left = b.wheel_left();
    s.wheel_right = b.wheel_right();
    s.motor_power = b.motor_power();
    s.distance = b.distance;
  };
  Eigen::Isometry3d mount =
      Eigen::Isometry3d::Identity();  // unit/chassis attitude in the robot frame
  if (cfg_.kind == PlatformKind::Sphere) {
    const SphereState& q = sphere_.state();
    const double R = sphere_.config().shell_radius;
    s.robot = Eigen::Translation3d(q.x, q.y, g.height + R / std::cos(g.slope)) *
              Eigen::AngleAxisd(q.yaw, Eigen::Vector3d::UnitZ());
    // theta > 0 swings the COM forward, i.e. rotates the unit nose-up: pitch (about +y) = -theta.
    // psi > 0 swings the COM to the left: rotation +psi about the heading axis.
    mount.linear() = (Ry(-q.theta) * Rx(q.psi)).toRotationMatrix();
    s.unit_pitch = -q.theta;
    s.unit_roll = q.psi;
    s.speed = R * q.phi_dot * std::cos(g.slope);
    s.yaw_rate = sphere_.yaw_rate();
    s.wheel_left = sphere_.wheel_left();
    s.wheel_right = sphere_.wheel_right();
    s.motor_power = sphere_.motor_power();
    s.distance = R * q.phi;
  } else if (is_mecanum(cfg_.kind)) {
    const MecanumBase& b = mecanum_;
    s.robot = Eigen::Translation3d(b.x, b.y, g.height + cfg_.base_height) *
              Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ());
    // Chassis follows the ground incline, pitches with load transfer, and vibrates with the
    // roller passes (two tones + random phases; amplitude grows with speed).
    const double amp = cfg_.vibration * std::min(1.0, std::abs(b.speed()) / 0.5);
    const double vp = amp * (std::sin(2 * M_PI * 17.0 * t + vib_phase_[0]) +
                             0.5 * std::sin(2 * M_PI * 31.0 * t + vib_phase_[1]));
    const double vr = amp * (std::sin(2 * M_PI * 13.0 * t + vib_phase_[2]) +
                             0.5 * std::sin(2 * M_PI * 29.0 * t + vib_phase_[3]));
    const double pitch_up = g.slope + b.pitch() + vp;
    mount.linear() = (Ry(-pitch_up) * Rx(vr)).toRotationMatrix();
    s.unit_pitch = -pitch_up;
    s.unit_roll = vr;
    copy_base(b);
  } else {
    const QuadrupedBase& b = quadruped_;
    s.robot =
        Eigen::Translation3d(b.x, b.y, g.height + cfg_.quadruped.body_height + b.height_offset()) *
        Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ());
    // The body levels itself on slopes only partly: legged controllers keep the trunk parallel
    // to the ground; plus the trot's pitch and roll.
    const double pitch_up = g.slope + b.pitch();
    mount.linear() = (Ry(-pitch_up) * Rx(b.roll())).toRotationMatrix();
    s.unit_pitch = -pitch_up;
    s.unit_roll = b.roll();
    copy_base(b);
  }
  Eigen::Isometry3d lidar_in_mount = Eigen::Isometry3d::Identity();
  lidar_in_mount.translation() = cfg_.lidar_offset;
  if (cfg_.kind == PlatformKind::StaticTilt)
    lidar_in_mount.linear() = Ry(cfg_.tilt_deg * M_PI / 180.0).toRotationMatrix();
  const Eigen::Isometry3d fixed_lidar =
      s.robot * mount * lidar_in_mount;  // LiDAR frame before any spin
  s.mount_angle = 0;
  if (cfg_.kind == PlatformKind::Rotating) {
    // Deterministic encoder angle: rotate_rate * t (t = sim time, 0 at start).
    s.mount_angle = cfg_.rotate_rate * t;
    s.lidar = fixed_lidar * Eigen::AngleAxisd(s.mount_angle, cfg_.rotate_axis);
    s.imu = fixed_lidar;  // IMU on the body, at the pivot of the spin
  } else {
    s.lidar = s.imu = fixed_lidar;
  }
}

}  // namespace peral::sim
