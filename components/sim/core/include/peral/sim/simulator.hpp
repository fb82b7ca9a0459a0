#pragma once
// peral::sim::Simulator — the whole simulated robot in one object, without DDS or a host.
//
//   auto world = peral::sim::World::load(peral::sim::World::resolve("lab"));
//   peral::sim::SimConfig cfg;                 // platform, LiDAR, IMU, rates
//   peral::sim::Simulator sim(world, cfg, /*seed=*/1);
//   peral::sim::SimOutput out;
//   for (int i = 1; i <= 100; ++i) {           // 10 s in 0.1 s steps
//     sim.set_wheels(10.0, 12.0);              // [rad/s] held until changed
//     sim.advance_to(0.1 * i, out);            // appends IMU samples, truth, finished frames
//   }
//   // out.frames[k].points: LiDAR-frame points with per-point t [s] from frames[k].stamp
//
// Time starts at 0 at the start pose. Dynamics run at `dynamics_rate` (RK4); each LiDAR point
// is cast from the LiDAR pose interpolated at its emission time (so frames carry real motion
// distortion). Wheel commands reach the platform through the CommandLink (latency), and the
// board's encoder reports come out as `feedback`. Every output for time t is produced once the
// dynamics have reached t + 1 step (the IMU is a central difference of the true IMU trajectory,
// state.imu). Same seed = same output. Platform `rotating`: the LiDAR spins on its mount by
// rotate_rate * t (t = sim time, 0 at start) while the IMU stays on the base, axes = the
// non-rotated LiDAR frame; points are in the spinning LiDAR frame (de-rotate them with
// lidar_ingest's mount_axis / mount_rate).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "peral/sim/command_link.hpp"
#include "peral/sim/imu_model.hpp"
#include "peral/sim/mid360_model.hpp"
#include "peral/sim/platform.hpp"
#include "peral/sim/ray_caster.hpp"
#include "peral/sim/wheel_encoder.hpp"
#include "peral/sim/world.hpp"

namespace peral::sim {

struct SimConfig {
  PlatformConfig platform;
  Mid360Config lidar;
  ImuConfig imu;
  double dynamics_rate{1000.0};     ///< [Hz] internal RK4 rate
  double ground_truth_rate{100.0};  ///< [Hz]
  bool lidar_enabled{true};
  std::optional<Pose2D> start;  ///< overrides the world's start pose
  CommandLinkConfig link;       ///< host -> board latency of set_wheels
  double feedback_rate{
      100.0};  ///< [Hz] board -> host wheel-speed reports (WHEEL_FB; SERIAL_PROTOCOL.md: >= 50 Hz)
};

struct LidarPoint {  ///< same memory layout as peral::PointXYZIT
  float x, y, z;
  float intensity;
  float t;  ///< [s] offset from the frame stamp
};

struct LidarFrame {
  double stamp{0};                 ///< [s] frame start
  std::vector<LidarPoint> points;  ///< LiDAR frame at each point's emission time, time-ordered
  std::uint32_t emitted{0};        ///< rays fired (points + misses + out of range)
};

struct GroundTruthSample {
  double t{0};
  PlatformState state;
  Eigen::Vector3d lidar_velocity{Eigen::Vector3d::Zero()};          ///< [m/s] world
  Eigen::Vector3d lidar_angular_velocity{Eigen::Vector3d::Zero()};  ///< [rad/s] world
  Eigen::Vector3d imu_angular_velocity{Eigen::Vector3d::Zero()};    ///< [rad/s] world (state.imu)
};

/// What the drive board reports (drive/feedback): wheel speeds from encoder counts over one
/// report period, in the drive/wheels convention.
struct WheelFeedback {
  double t{0};               ///< [s] end of the counting period
  double left{0}, right{0};  ///< [rad/s]
};

struct SimOutput {
  std::vector<ImuSample> imu;
  std::vector<GroundTruthSample> truth;
  std::vector<LidarFrame> frames;
  std::vector<WheelFeedback> feedback;
  void clear() {
    imu.clear();
    truth.clear();
    frames.clear();
    feedback.clear();
  }
};

class Simulator {
 public:
  Simulator(const World& world, SimConfig cfg, std::uint64_t seed);
  ~Simulator();
  /// [rad/s], held until changed; reaches the board link.latency after time() (at the next
  /// dynamics step when shorter).
  void set_wheels(double left, double right);
  /// Run until time t [s]; appends everything stamped in (previous t, t] to `out`.
  void advance_to(double t, SimOutput& out);
  double time() const;                 ///< [s] last output time
  const PlatformState& truth() const;  ///< state at time()
  Platform& platform() { return platform_; }
  RayCaster& caster() { return *caster_; }
  const Mid360Model& lidar() const { return lidar_; }
  const SimConfig& config() const { return cfg_; }

 private:
  void step_once(SimOutput& out);
  void emit_rays(const PlatformState& a, const PlatformState& b, std::int64_t t0_ns,
                 std::int64_t t1_ns);
  void finish_frame(SimOutput& out);
  GroundSample ground(double x, double y, double yaw, double z_hint);

  SimConfig cfg_;
  std::unique_ptr<RayCaster> caster_;
  Platform platform_;
  Mid360Model lidar_;
  ImuModel imu_;
  Rng lidar_rng_;
  CommandLink link_;
  WheelEncoder fb_left_, fb_right_;
  std::int64_t h_ns_, imu_ns_, gt_ns_, frame_ns_, fb_ns_;
  Eigen::Isometry3d imu_place_{Eigen::Isometry3d::Identity()};  ///< IMU chip in its mount frame
  std::int64_t step_{0};               ///< dynamics steps done; ring_[2] is at step_ * h
  std::array<PlatformState, 3> ring_;  ///< states at (step-2, step-1, step) * h
  std::uint64_t next_emission_{0};
  std::vector<Ray> rays_;
  std::vector<Eigen::Vector3f> dirs_;  ///< LiDAR-frame directions of rays_
  std::vector<float> times_;           ///< [s] absolute emission times of rays_
  std::vector<RayHit> hits_;
  std::vector<std::size_t> order_;  ///< beam-major cast order
  std::vector<Ray> sorted_;
  std::vector<RayHit> sorted_hits_;
  std::int64_t frame_index_{0};
};

}  // namespace peral::sim
