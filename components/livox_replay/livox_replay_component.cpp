// livox_replay: turns frames and IMU samples (from the simulator, or from a recording played
// into the host) into Livox SDK2 Mid-360 UDP packets on a socket, at the rate the sensor sends
// them, so the real `mid360` driver can be exercised end to end. Packets of a frame leave spread
// over the frame period after it (a cloud is only complete at its end), IMU packets with the same
// delay, so their relative timing is the sensor's. Faults can be injected: loss, reordering, a
// sensor clock reset.
#include <arpa/inet.h>

#include <deque>
#include <random>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/lidar_ingest/udp_socket.hpp"
#include "peral/livox_replay/livox_packetizer.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"

namespace peral::livox_replay {

class LivoxReplayComponent : public Component {
 public:
  struct Config {
    std::string in_points{"sensor/lidar_raw"};  ///< frames to packetize (PERAL layout, per-point t)
    std::string in_imu{"sensor/imu"};
    std::string dest_ip{"127.0.0.1"};        ///< where the driver listens
    int point_port{56301}, imu_port{56401};  ///< Mid-360 host ports (Livox SDK2 defaults)
    double send_delay{0.1};                  ///< [s] packet leaves at its sensor time + this
    double clock_reset_at{-1.0};  ///< [s] after start: inject a sensor clock jump (< 0: never)
    double clock_reset{-3.0};     ///< [s] size of that jump
    double gravity{9.80665};      ///< [m/s^2 per g] the Mid-360 reports acceleration in g
  };

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("in_points", cfg_.in_points, "Input frames (PointCloud2 with per-point t)");
    ctx.param("in_imu", cfg_.in_imu, "Input IMU samples");
    ctx.param("dest_ip", cfg_.dest_ip,
              "Destination IPv4 address of the packets (the driver's host)");
    ctx.param("point_port", cfg_.point_port, "Destination port of point packets", "UDP port",
              Range::closed(1, 65535));
    ctx.param("imu_port", cfg_.imu_port, "Destination port of IMU packets (0: none)", "UDP port",
              Range::closed(0, 65535));
    ctx.param("points_per_second", pk_.points_per_second, "Sensor shot rate (Mid-360: 200000)",
              "1/s", Range::closed(1e3, 2e6));
    // 1..100: a 1500-byte MTU holds 104 cartesian points.
    ctx.param("points_per_packet", pk_.points_per_packet, "Shots per point packet (Mid-360: 96)",
              "", Range::closed(1, 100));
    ctx.param("loss", pk_.loss, "Injected packet loss probability", "",
              Range{0.0, 1.0, false, true});
    ctx.param("reorder", pk_.reorder, "Injected probability of swapping a packet with the next", "",
              Range::closed(0, 1.0));
    ctx.param("send_delay", cfg_.send_delay,
              "A packet leaves at its sensor time plus this (one frame: clouds arrive whole)", "s",
              Range::closed(0, 1.0));
    ctx.param("clock_reset_at", cfg_.clock_reset_at,
              "Inject a sensor clock jump this long after start (< 0: never)", "s",
              Range::closed(-1e6, 1e6));
    ctx.param("clock_reset", cfg_.clock_reset, "Size of the injected clock jump", "s",
              Range::closed(-3600.0, 3600.0));
    in_addr addr{};  // every packet would fail to send, silently, to a bad address
    if (inet_pton(AF_INET, cfg_.dest_ip.c_str(), &addr) != 1)
      ctx.fail_param("dest_ip", "'" + cfg_.dest_ip + "' is not an IPv4 address (e.g. 127.0.0.1)");
    pk_.seed = ctx.seed();
    packetizer_ = LivoxPacketizer(pk_);
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        cfg_.in_points, [this](const auto& m) { on_frame(*m); }, Qos::sensor());
    if (cfg_.imu_port > 0)
      ctx.subscribe<sensor_msgs::msg::Imu>(
          cfg_.in_imu, [this](const auto& m) { on_imu(*m); }, Qos::sensor(400));
    ctx.timer(0.001, [this] { drain(); });
    ctx.timer(1.0, [this] { report(); });
    if (ctx.dry_run()) return;
    std::string why;
    if (!sock_.bind("0.0.0.0", 0, &why))
      ctx.fail_param("dest_ip", "cannot open a UDP socket: " + why);
  }

  void stop() override {
    for (auto& p : packetizer_.flush()) send(p);
    while (!queue_.empty()) send(queue_.front().pkt), queue_.pop_front();
  }

 private:
  struct Due {
    std::int64_t host_ns;
    OutPacket pkt;
  };

  // Sensor time -> host time: fixed at the first frame, so packets keep the sensor's spacing.
  std::int64_t host_due(std::uint64_t sensor_ns) const {
    return static_cast<std::int64_t>(sensor_ns) + offset_ns_;
  }

  void on_frame(const sensor_msgs::msg::PointCloud2& m) {
    std::string why;
    auto view = CloudView::make(m, &why);
    if (!view || !view->has_time()) {
      ++bad_frames_;
      return;
    }
    const Time stamp = from_msg(m.header().stamp());
    std::vector<lidar_ingest::RawPoint> pts(view->size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto q = view->point(i);
      pts[i] = {q.x, q.y, q.z, q.intensity, q.t};
    }
    if (!started_) {
      float t_max = 0.f;
      for (const auto& p : pts) t_max = std::max(t_max, p.t);
      offset_ns_ = ctx_->now().ns + static_cast<std::int64_t>(cfg_.send_delay * 1e9) -
                   (stamp.ns + static_cast<std::int64_t>(t_max * 1e9));
      started_ = true;
      start_ = ctx_->now();
    }
    inject_clock_reset();
    for (auto& p : packetizer_.frame(static_cast<std::uint64_t>(stamp.ns), pts))
      queue_.push_back({host_due(p.sensor_ns), std::move(p)});
    drain();
  }

  void on_imu(const sensor_msgs::msg::Imu& m) {
    if (!started_) return;  // packets only once the sensor-to-host mapping exists
    inject_clock_reset();
    const Eigen::Vector3d w = to_eigen(m.angular_velocity()),
                          a = to_eigen(m.linear_acceleration()) / cfg_.gravity;
    const float gyro[3] = {float(w.x()), float(w.y()), float(w.z())},
                acc[3] = {float(a.x()), float(a.y()), float(a.z())};
    const auto t = static_cast<std::uint64_t>(from_msg(m.header().stamp()).ns);
    auto p = packetizer_.imu(t, gyro, acc);
    // Keep the queue in due order: IMU samples interleave with the point packets of a frame.
    const std::int64_t due = host_due(t);
    auto it = queue_.end();
    while (it != queue_.begin() && std::prev(it)->host_ns > due) --it;
    queue_.insert(it, {due, std::move(p)});
  }

  void inject_clock_reset() {
    if (cfg_.clock_reset_at < 0.0 || reset_done_ ||
        (ctx_->now() - start_).sec() < cfg_.clock_reset_at)
      return;
    packetizer_.set_clock_offset(static_cast<std::int64_t>(cfg_.clock_reset * 1e9));
    reset_done_ = true;
    ctx_->log().info("injected a sensor clock jump of {} s", cfg_.clock_reset);
  }

  void drain() {
    const std::int64_t now = ctx_->now().ns;
    while (!queue_.empty() && queue_.front().host_ns <= now) {
      send(queue_.front().pkt);
      queue_.pop_front();
    }
  }

  void send(const OutPacket& p) {
    const int port = p.imu ? cfg_.imu_port : cfg_.point_port;
    if (!sock_.send_to(cfg_.dest_ip, static_cast<std::uint16_t>(port), p.bytes)) ++send_errors_;
  }

  void report() {
    const auto& s = packetizer_.stats();
    ctx_->report(send_errors_ || bad_frames_ ? DiagLevel::Warn : DiagLevel::Ok,
                 "livox replay to " + cfg_.dest_ip,
                 {{"packets", double(s.packets)},
                  {"imu_packets", double(s.imu_packets)},
                  {"returns", double(s.returns)},
                  {"shots", double(s.shots)},
                  {"lost_injected", double(s.lost)},
                  {"reordered_injected", double(s.reordered)},
                  {"off_grid", double(s.off_grid)},
                  {"queued", double(queue_.size())},
                  {"send_errors", double(send_errors_)},
                  {"bad_frames", double(bad_frames_)}});
  }

  Context* ctx_{nullptr};
  Config cfg_;
  PacketizerConfig pk_;
  LivoxPacketizer packetizer_;
  lidar_ingest::UdpSocket sock_;
  std::deque<Due> queue_;
  std::int64_t offset_ns_{0};
  bool started_{false}, reset_done_{false};
  Time start_{};
  std::uint64_t send_errors_{0}, bad_frames_{0};
};

}  // namespace peral::livox_replay

PERAL_REGISTER_COMPONENT(peral::livox_replay::LivoxReplayComponent, "livox_replay",
                         "Frames + IMU -> Livox Mid-360 UDP packets at the sensor's rate (loss, "
                         "reorder, clock reset injectable)")
