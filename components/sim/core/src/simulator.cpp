#include "peral/sim/simulator.hpp"

#include <cmath>
#include <limits>

namespace peral::sim {

namespace {
Pose2D start_of(const World& w, const SimConfig& c) {
  return c.start ? *c.start : w.start;
}
}  // namespace

Simulator::Simulator(const World& world, SimConfig cfg, std::uint64_t seed)
    : cfg_(cfg),
      caster_(std::make_unique<RayCaster>(world.mesh)),
      platform_(cfg.platform, start_of(world, cfg), Rng(seed).fork(1)),
      lidar_(cfg.lidar),
      imu_(cfg.imu, Rng(seed).fork(2)),
      lidar_rng_(Rng(seed).fork(3)),
      link_(cfg.link),
      fb_left_(cfg.platform.encoder_cpr),
      fb_right_(cfg.platform.encoder_cpr) {
  h_ns_ = std::llround(1e9 / cfg_.dynamics_rate);
  fb_ns_ = cfg_.feedback_rate > 0
               ? std::max<std::int64_t>(h_ns_, std::llround(1e9 / cfg_.feedback_rate))
               : 0;
  imu_ns_ = std::llround(1e9 / cfg_.imu.rate);
  imu_place_.linear() = (Eigen::AngleAxisd(cfg_.imu.rpy.z(), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(cfg_.imu.rpy.y(), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(cfg_.imu.rpy.x(), Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
  imu_place_.translation() = cfg_.imu.lever_arm;
  gt_ns_ = std::llround(1e9 / cfg_.ground_truth_rate);
  frame_ns_ = std::llround(1e9 / cfg_.lidar.frame_rate);
  const double z0 = platform_.state().robot.translation().z();
  platform_.place([&](double x, double y, double yaw) { return ground(x, y, yaw, z0); });
  ring_.fill(platform_.state());
  const auto ppf = lidar_.points_per_frame();
  rays_.reserve(ppf + 1024);
  dirs_.reserve(ppf + 1024);
  times_.reserve(ppf + 1024);
}

Simulator::~Simulator() = default;

void Simulator::set_wheels(double left, double right) {
  link_.send(time(), left, right);
}

double Simulator::time() const {
  return static_cast<double>(std::max<std::int64_t>(step_ - 1, 0) * h_ns_) * 1e-9;
}

const PlatformState& Simulator::truth() const {
  return ring_[1];
}

GroundSample Simulator::ground(double x, double y, double yaw, double z_hint) {
  // Three downward rays (behind, centre, ahead) from just above the robot: height and incline.
  constexpr float kHalf = 0.1f;
  const float top = static_cast<float>(z_hint + 0.3);
  const float cx = static_cast<float>(std::cos(yaw)) * kHalf,
              cy = static_cast<float>(std::sin(yaw)) * kHalf;
  const Eigen::Vector3f down(0, 0, -1);
  const std::array<Ray, 3> rays{Ray{{float(x) - cx, float(y) - cy, top}, down},
                                Ray{{float(x), float(y), top}, down},
                                Ray{{float(x) + cx, float(y) + cy, top}, down}};
  std::array<RayHit, 3> h;
  caster_->cast(rays, 0.f, 10.f, h);
  auto height = [&](int i) { return h[i].hit() ? double(top) - h[i].range : 0.0; };
  return {height(1), std::atan2(height(2) - height(0), 2.0 * kHalf)};
}

void Simulator::advance_to(double t, SimOutput& out) {
  const auto target = std::llround(t * 1e9);
  while ((step_ - 1) * h_ns_ < target) step_once(out);
}

void Simulator::step_once(SimOutput& out) {
  // 1. Dynamics one step ahead: the outputs for tp = (step-1)h need the state at tp + h. The
  //    step runs from step*h; commands that reached the board by then apply to it.
  const double z_hint = ring_[2].robot.translation().z();
  if (WheelSetPoint sp; link_.receive(static_cast<double>(step_ * h_ns_) * 1e-9, sp))
    platform_.set_wheels(sp.left, sp.right);
  const double t1 = static_cast<double>((step_ + 1) * h_ns_) * 1e-9;
  platform_.step(
      t1, static_cast<double>(h_ns_) * 1e-9,
      [&](double x, double y, double yaw) { return ground(x, y, yaw, z_hint); },
      [&](const Eigen::Vector3d& from, double yaw) {
        // Three horizontal rays (ahead, +-25 deg) so thin obstacles (chair legs) are not missed;
        // clearance = smallest distance along the direction of travel.
        constexpr float kSide = 0.436f;
        std::array<Ray, 3> rays;
        for (int i = 0; i < 3; ++i) {
          const float a = float(yaw) + float(i - 1) * kSide;
          rays[i] = {from.cast<float>(), Eigen::Vector3f(std::cos(a), std::sin(a), 0.f)};
        }
        std::array<RayHit, 3> hits;
        caster_->cast(rays, 0.f, 2.f, hits);
        double c = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i)
          if (hits[i].hit())
            c = std::min(c, double(hits[i].range) * std::cos(double(i - 1) * kSide));
        return c;
      });
  ring_[0] = ring_[1];
  ring_[1] = ring_[2];
  ring_[2] = platform_.state();
  ++step_;
  const std::int64_t tp = (step_ - 1) * h_ns_;
  const double tps = static_cast<double>(tp) * 1e-9, h = static_cast<double>(h_ns_) * 1e-9;
  // Encoders of the board's reports turn with the wheels of the step ending at tp.
  fb_left_.turn(ring_[1].wheel_left * h);
  fb_right_.turn(ring_[1].wheel_right * h);
  if (fb_ns_ > 0 && tp > 0 && tp % fb_ns_ == 0) {
    const double T = static_cast<double>(fb_ns_) * 1e-9;
    out.feedback.push_back({tps, fb_left_.sample(T), fb_right_.sample(T)});
  }

  // 2. LiDAR rays emitted in [tp - h, tp), then close the frame on its boundary.
  if (cfg_.lidar_enabled && tp > 0) {
    emit_rays(ring_[0], ring_[1], tp - h_ns_, tp);
    if (tp % frame_ns_ == 0) finish_frame(out);
  }
  // 3. IMU: central differences of the true IMU trajectory around tp (= the LiDAR's, except on
  //    the rotating platform, whose IMU is on the base).
  const auto rate_of = [h](const Eigen::Isometry3d& a,
                           const Eigen::Isometry3d& b) -> Eigen::Vector3d {
    const Eigen::AngleAxisd d(b.linear() * a.linear().transpose());
    return d.axis() * d.angle() / (2 * h);
  };
  //    The chip sits at imu_place_ on that mount (lever arm: its own centripetal and tangential
  //    acceleration; rotation: its own axes); its stamps carry time_offset.
  const Eigen::Vector3d w_world = rate_of(ring_[0].lidar, ring_[2].lidar);
  const Eigen::Vector3d w_imu_world = rate_of(ring_[0].imu, ring_[2].imu);
  if (tp > 0 && tp % imu_ns_ == 0) {
    const Eigen::Isometry3d c0 = ring_[0].imu * imu_place_, c1 = ring_[1].imu * imu_place_,
                            c2 = ring_[2].imu * imu_place_;
    const Eigen::Matrix3d R1 = c1.linear();
    const Eigen::Vector3d a_world =
        (c2.translation() - 2 * c1.translation() + c0.translation()) / (h * h);
    const Eigen::Vector3d f = R1.transpose() * (a_world + Eigen::Vector3d(0, 0, cfg_.imu.gravity));
    out.imu.push_back(
        imu_.measure(tps + cfg_.imu.time_offset, R1.transpose() * rate_of(c0, c2), f));
  }
  // 4. Ground truth.
  if (tp % gt_ns_ == 0) {
    GroundTruthSample g;
    g.t = tps;
    g.state = ring_[1];
    g.lidar_velocity = (ring_[2].lidar.translation() - ring_[0].lidar.translation()) / (2 * h);
    g.lidar_angular_velocity = w_world;
    g.imu_angular_velocity = w_imu_world;
    out.truth.push_back(g);
  }
}

void Simulator::emit_rays(const PlatformState& a, const PlatformState& b, std::int64_t t0_ns,
                          std::int64_t t1_ns) {
  const double pps = cfg_.lidar.points_per_second;
  const auto k_end =
      static_cast<std::uint64_t>(std::ceil(static_cast<double>(t1_ns) * 1e-9 * pps - 1e-6));
  if (k_end <= next_emission_) return;
  const std::size_t n = k_end - next_emission_, base = rays_.size();
  dirs_.resize(base + n);
  lidar_.directions(next_emission_, n, dirs_.data() + base);
  // Pose lerp factor and frame time advance linearly with the emission index.
  const double t0 = static_cast<double>(t0_ns) * 1e-9,
               inv_span = 1e9 / static_cast<double>(t1_ns - t0_ns);
  const double frame_t0 = static_cast<double>(frame_index_) / cfg_.lidar.frame_rate;
  const double tk0 = lidar_.emission_time(next_emission_), dtk = 1.0 / cfg_.lidar.points_per_second;
  const float s0 = static_cast<float>((tk0 - t0) * inv_span),
              ds = static_cast<float>(dtk * inv_span);
  const float ft0 = static_cast<float>(tk0 - frame_t0), dft = static_cast<float>(dtk);
  const Eigen::Vector3f pa = a.lidar.translation().cast<float>(),
                        dp = b.lidar.translation().cast<float>() - pa;
  const Eigen::Matrix3f Ra = a.lidar.linear().cast<float>(),
                        dR = b.lidar.linear().cast<float>() - Ra;
  rays_.resize(base + n);
  times_.resize(base + n);
  for (std::size_t i = 0; i < n; ++i) {
    const float s = std::clamp(s0 + float(i) * ds, 0.f, 1.f);
    // Within one 1 ms step rotations are tiny: the lerp of R*d is unit length to O(angle^2)
    // (< 1e-6 at 3 rad/s), so no normalisation.
    const Eigen::Vector3f& d = dirs_[base + i];
    rays_[base + i] = {pa + s * dp, Ra * d + s * (dR * d)};
    times_[base + i] = ft0 + float(i) * dft;
  }
  next_emission_ = k_end;
}

void Simulator::finish_frame(SimOutput& out) {
  LidarFrame f;
  f.stamp = static_cast<double>(frame_index_ * frame_ns_) * 1e-9;
  f.emitted = static_cast<std::uint32_t>(rays_.size());
  // Cast beam by beam (scan-line order): neighbouring rays are coherent, ~2x faster in Embree.
  const std::size_t n = rays_.size(),
                    nc = static_cast<std::size_t>(std::max(1, cfg_.lidar.channels));
  order_.clear();
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t i = c; i < n; i += nc) order_.push_back(i);
  sorted_.resize(n);
  for (std::size_t j = 0; j < n; ++j) sorted_[j] = rays_[order_[j]];
  sorted_hits_.resize(n);
  caster_->cast(sorted_, 0.f, static_cast<float>(cfg_.lidar.returns.max_range), sorted_hits_, true);
  hits_.resize(n);
  for (std::size_t j = 0; j < n; ++j) hits_[order_[j]] = sorted_hits_[j];
  f.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float r = lidar_.measure(hits_[i], lidar_rng_);
    if (r < 0) continue;
    const Eigen::Vector3f p = dirs_[i] * r;
    f.points.push_back({p.x(), p.y(), p.z(), Mid360Model::intensity(hits_[i]), times_[i]});
  }
  out.frames.push_back(std::move(f));
  rays_.clear();
  dirs_.clear();
  times_.clear();
  ++frame_index_;
}

}  // namespace peral::sim
