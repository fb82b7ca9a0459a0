#include "sim_recordings.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"
#include "peral/recording/mcap_format.hpp"
#include "peral/recording/topic_reader.hpp"
#include "peral/recording/topic_writer.hpp"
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

void append(SimRun& dst, const SimRun& src) {
  dst.imu.insert(dst.imu.end(), src.imu.begin(), src.imu.end());
  dst.truth.insert(dst.truth.end(), src.truth.begin(), src.truth.end());
  dst.frames.insert(dst.frames.end(), src.frames.begin(), src.frames.end());
}

// Drives the scenario; `step(cfg, t, out)` sees each 10 ms step's output, produced by time t,
// and first the state at t = 0 as one truth sample.
void run(const Scenario& s, std::uint64_t seed,
         const std::function<void(const sim::SimConfig&, double, const sim::SimOutput&)>& step) {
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
  sim::SimOutput out;
  out.truth.push_back({0.0, simu.truth()});
  step(cfg, 0.0, out);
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
    step(cfg, k * dt, out);
  }
}

// The messages of the sim component (components/sim/sim_component.cpp) for the same outputs.
sensor_msgs::msg::Imu imu_msg(const sim::ImuConfig& ic, const sim::ImuSample& s) {
  sensor_msgs::msg::Imu m;
  m.header(make_header(Time::from_sec(s.t), "lidar"));
  m.orientation().w(1.0);
  m.orientation_covariance()[0] = -1.0;  // no orientation estimate (ROS convention)
  m.angular_velocity(to_msg_vec(s.gyro));
  m.linear_acceleration(to_msg_vec(s.accel));
  for (int i = 0; i < 3; ++i) {
    m.angular_velocity_covariance()[4 * i] =
        ic.gyro_noise_density * ic.gyro_noise_density * ic.rate;
    m.linear_acceleration_covariance()[4 * i] =
        ic.accel_noise_density * ic.accel_noise_density * ic.rate;
  }
  return m;
}

msg::GroundTruth truth_msg(const sim::GroundTruthSample& g) {
  const auto& s = g.state;
  msg::GroundTruth m;
  m.header(make_header(Time::from_sec(g.t), "world"));
  m.robot(to_msg(s.robot));
  m.lidar(to_msg(s.lidar));
  m.twist().linear().x(s.speed);
  m.twist().angular().z(s.yaw_rate);
  m.unit_pitch(s.unit_pitch);
  m.unit_roll(s.unit_roll);
  m.wheel_left(s.wheel_left);
  m.wheel_right(s.wheel_right);
  m.motor_power(s.motor_power);
  return m;
}

sensor_msgs::msg::PointCloud2 frame_msg(const sim::LidarFrame& f) {
  static_assert(sizeof(sim::LidarPoint) == sizeof(PointXYZIT));
  std::vector<PointXYZIT> pts(f.points.size());
  if (!pts.empty()) std::memcpy(pts.data(), f.points.data(), pts.size() * sizeof(PointXYZIT));
  const auto st = to_msg(Time::from_sec(f.stamp));
  return make_cloud(pts, "lidar", st.sec(), st.nanosec());
}

// True when `path` ends with the MCAP magic, which only a closed file does.
bool closed_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const auto n = static_cast<std::streamoff>(sizeof recording::mcap::kMagic);
  if (!in || in.tellg() < 2 * n) return false;
  char tail[sizeof recording::mcap::kMagic];
  in.seekg(-n, std::ios::end);
  return static_cast<bool>(in.read(tail, n)) &&
         std::memcmp(tail, recording::mcap::kMagic, sizeof tail) == 0;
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
  } else if (name == "tactical_fig8") {
    // The paper experiment's figure-8 in the tactical world (1 m circles tangent at (0, -1.5),
    // heading +x, as config/experiments/paper.yaml drives it), 30 s: the benchmarks' large map.
    s.world = "tactical";
    s.path = "figure8";
    s.radius = 1.0;
    s.duration = 30;
    s.excitation = true;
    s.start_x = 0.0, s.start_y = -1.5, s.start_yaw = 0;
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
                             "corridor_40m, lab_fig8_imu_mounted, tactical_fig8)");
  }
  return s;
}

SimRun simulate(const Scenario& s, std::uint64_t seed, bool keep,
                const std::function<void(const SimRun&)>& sink) {
  SimRun rec;
  rec.name = s.name;
  run(s, seed, [&](const sim::SimConfig&, double t, const sim::SimOutput& out) {
    SimRun chunk;
    for (const auto& m : out.imu) chunk.imu.push_back({m.t, m.gyro, m.accel});
    for (const auto& g : out.truth) chunk.truth.push_back({g.t, g.state.lidar, g.state.robot});
    for (const auto& f : out.frames) {
      LidarFrame lf;
      lf.stamp = f.stamp;
      lf.points.reserve(f.points.size());
      for (const auto& p : f.points)
        lf.points.push_back({Eigen::Vector3f(p.x, p.y, p.z), p.t, p.intensity});
      chunk.frames.push_back(std::move(lf));
    }
    if (t == 0.0) rec.initial_lidar = out.truth.front().state.lidar;
    if (sink) sink(chunk);
    if (keep) append(rec, chunk);
  });
  return rec;
}

void record(const Scenario& s, std::uint64_t seed, const std::string& path) {
  recording::TopicWriter w;
  std::string err;
  if (!w.open(path, {}, &err)) throw std::runtime_error(err);
  run(s, seed, [&](const sim::SimConfig& cfg, double t, const sim::SimOutput& out) {
    const auto at = static_cast<std::uint64_t>(Time::from_sec(t).ns);
    bool ok = true;
    for (const auto& g : out.truth) ok &= w.write("sim/ground_truth", truth_msg(g), at);
    for (const auto& m : out.imu) ok &= w.write("imu", imu_msg(cfg.imu, m), at);
    for (const auto& f : out.frames) ok &= w.write("lidar/raw", frame_msg(f), at);
    if (!ok) throw std::runtime_error(path + ": a message did not serialise");
  });
  if (!w.close()) throw std::runtime_error(path + ": " + w.error());
}

SimRun load_recording(const std::string& path) {
  recording::TopicReader r;
  std::string err;
  if (!r.open(path, &err)) throw std::runtime_error(err);
  SimRun rec;
  rec.name = std::filesystem::path(path).stem().string();
  recording::TopicMessage m;
  while (r.next(m)) {
    if (auto imu = m.as<sensor_msgs::msg::Imu>(); imu && m.topic == "imu") {
      rec.imu.push_back({from_msg(imu->header().stamp()).sec(), to_eigen(imu->angular_velocity()),
                         to_eigen(imu->linear_acceleration())});
    } else if (auto gt = m.as<msg::GroundTruth>(); gt && m.topic == "sim/ground_truth") {
      rec.truth.push_back(
          {from_msg(gt->header().stamp()).sec(), to_eigen(gt->lidar()), to_eigen(gt->robot())});
    } else if (auto cloud = m.as<sensor_msgs::msg::PointCloud2>();
               cloud && m.topic == "lidar/raw") {
      std::string why;
      auto v = CloudView::make(*cloud, &why);
      if (!v) throw std::runtime_error(path + ": lidar/raw message: " + why);
      LidarFrame f;
      f.stamp = from_msg(cloud->header().stamp()).sec();
      f.points.resize(v->size());
      for (std::size_t i = 0; i < v->size(); ++i) {
        const PointXYZIT q = v->point(i);
        f.points[i] = {Eigen::Vector3f(q.x, q.y, q.z), q.t, q.intensity};
      }
      rec.frames.push_back(std::move(f));
    }
  }
  if (r.status().state != recording::McapReadStatus::State::Complete)
    throw std::runtime_error(path + ": " +
                             (r.status().error.empty() ? "not complete" : r.status().error));
  if (rec.imu.empty() || rec.truth.empty() || rec.frames.empty())
    throw std::runtime_error(path + ": needs imu, lidar/raw and sim/ground_truth messages (has " +
                             std::to_string(rec.imu.size()) + ", " +
                             std::to_string(rec.frames.size()) + ", " +
                             std::to_string(rec.truth.size()) + ")");
  rec.initial_lidar = rec.truth.front().lidar;
  return rec;
}

std::string cached_recording_path(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PERAL_BIN_DIR) / ".." / "odometry_recordings";
  const fs::path file = dir / (name + ".mcap");
  fs::create_directories(dir);
  fs::remove(dir / (name + ".rec"));  // the private format these tests used before MCAP
  // Tests run as parallel processes: one records, the others wait on the lock. A recorder killed
  // mid-run leaves a file without the closing magic (McapWriter::close writes it last): recorded
  // again.
  const int fd = ::open((file.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0)
    throw std::runtime_error(file.string() + ".lock: " + std::strerror(errno));
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }  // closing drops the lock
  } unlock{fd};
  if (!closed_mcap(file.string())) record(scenario(name), 1, file.string());
  return file.string();
}

SimRun cached_recording(const std::string& name) {
  return load_recording(cached_recording_path(name));
}

}  // namespace peral::odometry::test
