#include "peral/sim/platform_specs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::sim {
namespace {

constexpr double kPcDensity = 1200.0;                    ///< [kg/m^3] polycarbonate
constexpr double kShellRadius = 0.125;                   ///< [m] 25 cm shell (paper)
const Eigen::Vector3d kMid360Size(0.065, 0.065, 0.060);  ///< [m] datasheet

double shell_mass() {
  return 4.0 * M_PI * kShellRadius * kShellRadius * kPeralShellThickness * kPcDensity;
}

}  // namespace

GearmotorSpec peral_gearmotor() {
  return GearmotorSpec{};
}

namespace {
double armature_resistance(const GearmotorSpec& g) {
  return g.rated_voltage / g.stall_current;
}
double back_emf_constant(const GearmotorSpec& g) {  // [V per rad/s] at the output shaft
  return (g.rated_voltage - g.no_load_current * armature_resistance(g)) /
         (g.no_load_rpm * 2 * M_PI / 60.0);
}
/// The mecanum base's motors: the same 25D HP 12 V motor with the 34.014:1 gearbox (speed and
/// torque scale with the ratio, counts 48 x 34.014).
GearmotorSpec mecanum_gearmotor() {
  GearmotorSpec g;
  const double k = 34.014 / 46.85;
  g.no_load_rpm /= k;
  g.stall_torque *= k;
  g.counts_per_rev = 48.0 * 34.014;
  return g;
}
}  // namespace

double gearmotor_no_load_speed(const GearmotorSpec& g) {
  return (g.battery_voltage - g.no_load_current * armature_resistance(g)) / back_emf_constant(g);
}

double gearmotor_stall_torque(const GearmotorSpec& g) {
  return g.stall_torque * (g.battery_voltage / armature_resistance(g) - g.no_load_current) /
         (g.stall_current - g.no_load_current);
}

double gearmotor_deadband(const GearmotorSpec& g) {
  return g.no_load_current * armature_resistance(g) / back_emf_constant(g);
}

std::vector<Part> peral_drive_unit_parts() {
  // Unit frame: origin at the shell centre, z up, x forward. The MID360 stands on the unit's top
  // plate at the shell's equator; battery, motors and ballast hang below. PLATFORMS.md lists
  // the sources; the ballast closes the paper's 1.8 kg total.
  std::vector<Part> p{
      {"MID360", 0.265, {0, 0, 0.030}, kMid360Size, PartShape::Box},
      {"battery 3S 2200 mAh LiPo", 0.185, {0, 0, -0.095}, {0.034, 0.105, 0.025}, PartShape::Box},
      {"motor left (25 mm gearmotor + encoder)",
       0.095,
       {0, 0.035, -0.075},
       {0.025, 0.025, 0.060},
       PartShape::CylinderY},
      {"motor right", 0.095, {0, -0.035, -0.075}, {0.025, 0.025, 0.060}, PartShape::CylinderY},
      {"wheel left (70 mm)",
       0.020,
       {0, 0.060, -0.075},
       {0.070, 0.070, 0.010},
       PartShape::CylinderY},
      {"wheel right", 0.020, {0, -0.060, -0.075}, {0.070, 0.070, 0.010}, PartShape::CylinderY},
      {"controller + motor driver + DC-DC",
       0.060,
       {0, 0, -0.045},
       {0.080, 0.060, 0.015},
       PartShape::Box},
      {"chassis (plates, brackets, fasteners, cables)",
       0.200,
       {0, 0, -0.045},
       {0.100, 0.110, 0.090},
       PartShape::Box},
  };
  double sum = 0;
  for (const auto& q : p) sum += q.mass;
  p.push_back({"steel ballast plate",
               kPeralTotalMass - shell_mass() - sum,
               {0, 0, -0.105},
               {0.060, 0.060, 0.010},
               PartShape::Box});
  return p;
}

PlatformConfig platform_defaults(PlatformKind kind) {
  PlatformConfig c;
  c.kind = kind;
  // Sphere: everything from the parts.
  const MassProperties u = mass_properties(peral_drive_unit_parts());
  SphereConfig& s = c.sphere;
  s.shell_radius = kShellRadius;
  s.shell_mass = shell_mass();
  s.shell_inertia = 0.0;  // thin shell 2/3 M R^2
  s.unit_mass = u.mass;
  s.unit_com_offset = -u.com.z();
  s.unit_inertia = u.inertia(1, 1);
  s.unit_roll_inertia = u.inertia(0, 0);
  s.unit_yaw_inertia = u.inertia(2, 2);
  // Drive as built: the gearmotors' catalogue line on the 3S battery.
  const GearmotorSpec gm = peral_gearmotor();
  s.max_wheel_speed = gearmotor_no_load_speed(gm);
  s.motor_stall_torque = gearmotor_stall_torque(gm);
  s.deadband = gearmotor_deadband(gm);
  s.encoder_cpr = gm.counts_per_rev;
  c.encoder_cpr = gm.counts_per_rev;
  const GearmotorSpec mm = mecanum_gearmotor();
  c.mecanum.max_wheel_speed = gearmotor_no_load_speed(mm);
  c.mecanum.deadband = gearmotor_deadband(mm);
  switch (kind) {
    case PlatformKind::Sphere:
      c.lidar_offset = {0, 0, kMid360OpticalHeight};  // base on the top plate at the equator
      break;
    case PlatformKind::Wheeled:
    case PlatformKind::StaticTilt:
      // Mecanum base: reference point 0.125 m above the floor; MID360 on the top plate at 0.16 m.
      c.base_height = 0.125;
      c.lidar_offset = {0, 0, 0.16 + kMid360OpticalHeight - c.base_height};
      c.tilt_deg = kind == PlatformKind::StaticTilt ? 10.0 : 0.0;
      // Reports in the drive/wheels convention: a command-convention wheel turns r_m / r_c as fast.
      c.encoder_cpr = mm.counts_per_rev * c.mecanum.command_radius / c.mecanum.wheel_radius;
      break;
    case PlatformKind::Rotating:
      // Quadruped: trunk reference point at body_height, LiDAR optical centre at 0.70 m.
      c.lidar_offset = {0, 0, 0.70 - c.quadruped.body_height};
      c.encoder_cpr = 0;  // the gait controller reports body velocity, not counts
      break;
  }
  return c;
}

double lidar_height_at_rest(const PlatformConfig& c) {
  switch (c.kind) {
    case PlatformKind::Sphere:
      return c.sphere.shell_radius + c.lidar_offset.z();
    case PlatformKind::Rotating:
      return c.quadruped.body_height + c.lidar_offset.z();
    default:
      return c.base_height + c.lidar_offset.z();
  }
}

BlindRadius floor_blind_radius(const PlatformConfig& c, double elev_min_deg, double mount_angle) {
  const double h = lidar_height_at_rest(c), el = elev_min_deg * M_PI / 180.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (c.kind == PlatformKind::StaticTilt)
    R = Eigen::AngleAxisd(c.tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  if (c.kind == PlatformKind::Rotating)
    R = Eigen::AngleAxisd(mount_angle, c.rotate_axis.normalized()).toRotationMatrix();
  BlindRadius b{std::numeric_limits<double>::infinity(), 0.0};
  // Lowest ray at each azimuth: the lower FOV edge (elevation el) of the LiDAR frame. Where the
  // mount tilts the whole band, every elevation in the band is checked for the steepest one.
  for (int i = 0; i < 720; ++i) {
    const double az = 2 * M_PI * i / 720.0;
    double steepest = -1.0;  // most negative world z among the band's rays at this azimuth
    for (int j = 0; j <= 59; ++j) {
      const double e = el + j * M_PI / 180.0;
      const Eigen::Vector3d d =
          R * Eigen::Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
      steepest = std::max(steepest, -d.z());
    }
    const double r = steepest > 1e-9 ? h * std::sqrt(1.0 - steepest * steepest) / steepest
                                     : std::numeric_limits<double>::infinity();
    b.min = std::min(b.min, r);
    b.max = std::max(b.max, r);
  }
  return b;
}

std::string validate_platform(const PlatformConfig& c) {
  if (c.kind != PlatformKind::Sphere) return "";
  // The unit turns about the shell centre, so a point of the unit stays at the same distance from
  // the centre at every swing angle: inside at rest = inside always. Check the optical centre
  // and the eight corners of the MID360 body (base kMid360OpticalHeight below the optical centre).
  const double inner = c.sphere.shell_radius - kPeralShellThickness;
  if (c.lidar_offset.norm() >= inner)
    return "sphere: the LiDAR optical centre (lidar_offset, " +
           std::to_string(c.lidar_offset.norm()) +
           " m from the centre) is outside the shell (inner radius " + std::to_string(inner) +
           " m)";
  const Eigen::Vector3d base = c.lidar_offset - Eigen::Vector3d(0, 0, kMid360OpticalHeight);
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {0, 1}) {
        const Eigen::Vector3d corner =
            base + Eigen::Vector3d(0.5 * sx * kMid360Size.x(), 0.5 * sy * kMid360Size.y(),
                                   sz * kMid360Size.z());
        if (corner.norm() >= inner)
          return "sphere: the MID360 body (65 x 65 x 60 mm) would stick out of the shell at "
                 "lidar_offset z = " +
                 std::to_string(c.lidar_offset.z()) + " m (a corner " +
                 std::to_string(corner.norm()) + " m from the centre, inner radius " +
                 std::to_string(inner) + " m)";
      }
  return "";
}

}  // namespace peral::sim
