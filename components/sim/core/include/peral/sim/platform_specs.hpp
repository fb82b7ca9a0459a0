#pragma once
// The paper's three robots (Table I) as built: part lists, masses, LiDAR mounts. Every number
// and its source: components/sim/PLATFORMS.md. The sim component starts from these defaults.
#include <string>
#include <vector>

#include "peral/sim/platform.hpp"
#include "peral/sim/rigid_parts.hpp"

namespace peral::sim {

constexpr double kMid360OpticalHeight =
    0.047;  ///< [m] optical centre above the MID360's base (PLATFORMS.md)
constexpr double kPeralShellThickness = 0.0025;  ///< [m] polycarbonate shell wall
constexpr double kPeralTotalMass = 1.8;          ///< [kg] paper Table I

/// A brushed DC gearmotor from its catalogue line (rated voltage, no-load speed and current,
/// stall current and torque) run from a battery; PLATFORMS.md "Drive as built" derives the rest.
struct GearmotorSpec {
  double rated_voltage{12.0};      ///< [V]
  double no_load_rpm{220.0};       ///< [rpm] at the output shaft, rated voltage
  double no_load_current{0.3};     ///< [A] (the motor's own friction)
  double stall_current{5.0};       ///< [A] at rated voltage
  double stall_torque{1.471};      ///< [N m] output shaft, rated voltage (15 kg cm)
  double counts_per_rev{2248.86};  ///< [counts] quadrature counts per output revolution
  double battery_voltage{11.1};    ///< [V] 3S LiPo nominal
};
/// Pololu #4845, 25D HP 12 V 46.85:1 with 48 CPR encoder (datasheet values), on 3S: the sphere's
/// drive.
GearmotorSpec peral_gearmotor();
/// No-load speed at the battery [rad/s]: (V_b - I_0 R_a) / k_e, R_a = V / I_stall, k_e = (V - I_0
/// R_a) / w_nl.
double gearmotor_no_load_speed(const GearmotorSpec& g);
/// Stall torque at the battery [N m]: stall torque * (V_b / R_a - I_0) / (I_stall - I_0).
double gearmotor_stall_torque(const GearmotorSpec& g);
/// Start speed [rad/s]: the speed whose back-EMF voltage equals I_0 R_a, the voltage needed to
/// turn the motor against its own friction; the board drives no set point below it.
double gearmotor_deadband(const GearmotorSpec& g);

/// The PERAL drive unit in its own frame (origin = shell centre, z up, unit hanging at rest).
std::vector<Part> peral_drive_unit_parts();
/// Every parameter of `kind` from PLATFORMS.md (sphere: masses, COM offset and inertias from the
/// parts).
PlatformConfig platform_defaults(PlatformKind kind);

/// LiDAR optical centre above a flat floor with the robot at rest [m].
double lidar_height_at_rest(const PlatformConfig& cfg);
struct BlindRadius {
  double min{0},
      max{0};  ///< [m] over azimuth; max = +inf where the lower FOV edge does not reach the floor
};
/// Radius of the floor disk the LiDAR cannot see at rest (lower FOV edge `elev_min_deg` < 0),
/// from the LiDAR's foot point; the rotating mount at mount angle `mount_angle` [rad].
BlindRadius floor_blind_radius(const PlatformConfig& cfg, double elev_min_deg,
                               double mount_angle = 0.0);
/// "" when the configuration is physically possible, else why (sphere: the MID360 body and its
/// optical centre must stay inside the shell at every swing angle).
std::string validate_platform(const PlatformConfig& cfg);

}  // namespace peral::sim
