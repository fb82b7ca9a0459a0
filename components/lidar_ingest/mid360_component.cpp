// mid360: Livox Mid-360 driver. Receives the SDK2 point-cloud and IMU UDP streams (the LiDAR
// pushes them once configured with this host's IP, e.g. by Livox Viewer or the SDK), groups
// points into fixed-period frames and publishes lidar/raw (PERAL layout) and imu.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/lidar_ingest/livox_frame_assembler.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"
#include "peral/lidar_ingest/source_lock.hpp"
#include "peral/lidar_ingest/udp_socket.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"

namespace peral::lidar_ingest {

class Mid360Component : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("bind_ip", bind_ip_, "Local IPv4 address to receive on (0.0.0.0: all)");
    ctx.param("sensor_ip", sensor_ip_,
              "IPv4 address the sensor sends from (empty: any). Each stream locks onto the address "
              "and port of its first valid packet; datagrams from other senders are refused "
              "(foreign_packets)");
    ctx.param("relock_after", relock_after_,
              "Silence of the locked sender after which another sender may take the stream over "
              "(sensor replaced or rebooted onto a new port)",
              "s", Range::closed(0.01, 3600));
    ctx.param("point_port", point_port_, "Host port of the point-cloud stream", "UDP port",
              Range::closed(0, 65535));
    ctx.param("imu_port", imu_port_, "Host port of the IMU stream (0: no IMU)", "UDP port",
              Range::closed(0, 65535));
    ctx.param("frame_period", frame_period_, "Integration window per published frame", "s",
              Range::positive(1));
    ctx.param("frame_id", frame_id_, "frame_id of lidar/raw and imu");
    ctx.choice_param("time_source", time_source_, {"host", "sensor"},
                     "host: shift sensor time to the host clock at the first packet; sensor: use "
                     "it as is (PTP/GPS)");
    ctx.param("check_crc", check_crc_,
              "Verify the packet CRC-32 over timestamp + data (off only for broken firmware)");
    ctx.param("max_frame_points", max_frame_points_,
              "Points kept per frame; more in one window are dropped (counted)", "points",
              Range::closed(1000, 2e7));
    ctx.param("max_frame_open", max_frame_open_,
              "Host time an open frame may outlive its window before it is published as is", "s",
              Range::positive(60));
    ctx.param("max_clock_jump", max_clock_jump_,
              "Sensor-time step between packets treated as a clock jump (confirmed by a second "
              "packet) or an outlier",
              "s");
    ctx.param("poll_period", poll_period_, "Socket polling period", "s", Range::positive(1));
    ctx.param("acc_scale", acc_scale_, "Accelerometer unit conversion (Mid-360 reports g)",
              "m/s^2 per g", Range::positive(1e3));
    ctx.param("points_topic", points_topic_, "Output cloud topic");
    ctx.param("imu_topic", imu_topic_, "Output IMU topic");
    if (!(max_clock_jump_ > frame_period_ && max_clock_jump_ <= 3600))
      ctx.fail_param("max_clock_jump", "must be in (frame_period, 3600] s");
    SourceLockConfig lock;
    lock.relock_after = relock_after_;
    if (!sensor_ip_.empty()) {
      lock.sensor_ip = parse_ipv4(sensor_ip_);
      if (!lock.sensor_ip) ctx.fail_param("sensor_ip", "not a dotted IPv4 address");
    }
    points_src_ = SourceLock(lock);
    imu_src_ = SourceLock(lock);
    assembler_ = LivoxFrameAssembler({frame_period_, static_cast<std::size_t>(max_frame_points_),
                                      max_frame_open_, max_clock_jump_});
    cloud_pub_ = ctx.publish<sensor_msgs::msg::PointCloud2>(points_topic_, Qos::sensor());
    imu_pub_ = ctx.publish<sensor_msgs::msg::Imu>(imu_topic_, Qos::sensor(200));
    if (ctx.dry_run()) return;
    std::string why;
    if (!points_sock_.bind(bind_ip_, static_cast<std::uint16_t>(point_port_), &why))
      ctx.fail_param("point_port", why);
    if (imu_port_ > 0 && !imu_sock_.bind(bind_ip_, static_cast<std::uint16_t>(imu_port_), &why))
      ctx.fail_param("imu_port", why);
    ctx.timer(poll_period_, [this] { poll(); });
    ctx.timer(1.0, [this] { report(); });
  }

  void stop() override {
    if (auto f = assembler_.flush()) publish_frame(*f);
  }

 private:
  // Sensor -> host time by one offset per sensor timeline (assembler epoch), anchored at the
  // first sample of that timeline, never before a stamp already published (stamps stay
  // monotonic across a clock reset); frames of the previous epoch still use its offset.
  Time to_host(std::uint64_t sensor_ns, std::uint64_t epoch) {
    if (time_source_ == "sensor") return Time{static_cast<std::int64_t>(sensor_ns)};
    if (!offset_ || epoch > offset_epoch_) {
      prev_offset_ = offset_.value_or(0);
      offset_ = std::max(ctx_->now().ns, last_stamp_ + 1) - static_cast<std::int64_t>(sensor_ns);
      offset_epoch_ = epoch;
    }
    return Time{static_cast<std::int64_t>(sensor_ns) +
                (epoch < offset_epoch_ ? prev_offset_ : *offset_)};
  }

  void poll() {
    const std::int64_t now = ctx_->now().ns;
    for (int i = 0; i < 4096 && points_sock_.receive(buf_, &from_.ip, &from_.port); ++i) {
      const LivoxPacket p = livox::parse(buf_.data(), buf_.size(), check_crc_);
      // IMU may share the point port when so configured: it comes from the sensor's IMU port,
      // so it has its own lock.
      const bool imu = p.ok && p.header.data_type == livox::kImu;
      if (!(imu ? imu_src_ : points_src_).accept(from_, now, p.ok)) continue;
      if (!p.ok) {
        ++count_["bad_packet_" + p.why];
        continue;
      }
      if (imu) {
        publish_imu(p);
        continue;
      }
      if (points_src_.stats().changes > points_changes_) {
        points_changes_ = points_src_.stats().changes;
        assembler_.new_sender();
      }
      for (auto& f : assembler_.add(p, now)) publish_frame(f);
    }
    if (auto f = assembler_.tick(now)) publish_frame(*f);
    for (int i = 0; i < 1024 && imu_sock_.receive(buf_, &from_.ip, &from_.port); ++i) {
      const LivoxPacket p = livox::parse(buf_.data(), buf_.size(), check_crc_);
      const bool imu = p.ok && p.header.data_type == livox::kImu;
      if (!imu_src_.accept(from_, now, imu)) continue;
      if (!imu) {
        ++count_[p.ok ? "bad_packet_not_imu" : "bad_packet_" + p.why];
        continue;
      }
      publish_imu(p);
    }
  }

  void publish_frame(const AssembledFrame& f) {
    static_assert(sizeof(RawPoint) == sizeof(PointXYZIT));
    std::vector<PointXYZIT> pts(f.points.size());
    std::memcpy(pts.data(), f.points.data(), f.points.size() * sizeof(RawPoint));
    const Time t = to_host(f.stamp_ns, f.epoch);
    last_stamp_ = std::max(last_stamp_, t.ns);
    const auto st = to_msg(t);
    cloud_pub_.publish(make_cloud(pts, frame_id_, st.sec(), st.nanosec()));
    ++count_["frames"];
  }

  void publish_imu(const LivoxPacket& p) {
    for (const auto& m : p.imu) {
      const Time t = to_host(m.t_ns, assembler_.epoch());
      // Host mode: a sample far from now is off the sensor's timeline (a jump not yet confirmed
      // by the point stream, or a stray stamp); publishing it would break IMU time order.
      if (time_source_ == "host" &&
          std::abs(t.ns - ctx_->now().ns) > static_cast<std::int64_t>(max_clock_jump_ * 1e9)) {
        ++count_["imu_time_outliers"];
        continue;
      }
      last_stamp_ = std::max(last_stamp_, t.ns);
      sensor_msgs::msg::Imu msg;
      msg.header(make_header(t, frame_id_));
      msg.angular_velocity(to_msg_vec({m.gyro[0], m.gyro[1], m.gyro[2]}));
      msg.linear_acceleration(
          to_msg_vec(Eigen::Vector3d(m.acc[0], m.acc[1], m.acc[2]) * acc_scale_));
      msg.orientation_covariance()[0] = -1;  // no orientation estimate
      imu_pub_.publish(std::move(msg));
      ++count_["imu"];
    }
  }

  void report() {
    const auto& a = assembler_.stats();
    const auto& q = a.sequence;
    std::vector<std::pair<std::string, double>> c{
        {"packets", double(a.packets)},
        {"points", double(a.points)},
        {"late_points", double(a.late_points)},
        {"overflow_points", double(a.overflow_points)},
        {"lost_packets", double(q.lost)},
        {"reordered_packets", double(q.reordered)},
        {"duplicate_packets", double(q.duplicates)},
        {"sequence_restarts", double(q.restarts)},
        {"clock_jumps", double(a.clock_jumps)},
        {"outlier_packets", double(a.outlier_packets)},
        {"time_type_changes", double(a.time_type_changes)},
        {"stale_frames", double(a.stale_frames)},
        {"foreign_packets", double(points_src_.stats().refused + imu_src_.stats().refused)},
        {"source_changes", double(points_src_.stats().changes + imu_src_.stats().changes)}};
    // Warn on anything outside bytes did to us; say which, so "ok" means ok.
    std::vector<std::string> why;
    if (q.lost > last_.lost) why.push_back("packets lost");
    if (a.late_points > last_late_ || a.overflow_points > last_overflow_)
      why.push_back("points dropped (late / overfull frame)");
    if (a.clock_jumps + a.outlier_packets + a.time_type_changes > last_clock_)
      why.push_back("sensor clock jumped");
    if (a.packets > last_packets_ && a.frames == last_frames_)
      why.push_back("packets but no frames (sensor clock stuck?)");
    std::uint64_t bad = 0;
    for (const auto& [k, v] : count_) {
      c.emplace_back(k, static_cast<double>(v));
      if (k.rfind("bad_packet", 0) == 0 || k == "imu_time_outliers") bad += v;
    }
    if (bad > last_bad_) why.push_back("bad packets");
    for (auto* l : {&points_src_, &imu_src_}) {
      auto& last = l == &points_src_ ? last_refused_points_ : last_refused_imu_;
      if (l->stats().refused > last) {
        std::string m = "packets from another sender refused (";
        m += l->last_refused()->str();
        if (l->locked()) m.append(", stream locked on ").append(l->locked()->str());
        why.push_back(m + ")");
      }
      last = l->stats().refused;
    }
    last_ = q, last_late_ = a.late_points, last_overflow_ = a.overflow_points, last_bad_ = bad;
    last_clock_ = a.clock_jumps + a.outlier_packets + a.time_type_changes;
    last_packets_ = a.packets, last_frames_ = a.frames;
    std::string text = a.packets == 0 ? "no packets yet" : "ok";
    if (!why.empty()) {
      text = why[0];
      for (std::size_t i = 1; i < why.size(); ++i) text += "; " + why[i];
    }
    ctx_->report(why.empty() ? DiagLevel::Ok : DiagLevel::Warn, text, c);
  }

  Context* ctx_{nullptr};
  std::string bind_ip_{"0.0.0.0"}, frame_id_{"lidar"}, time_source_{"host"};
  std::string points_topic_{"lidar/raw"}, imu_topic_{"imu"}, sensor_ip_;
  double relock_after_{2.0};
  SourceLock points_src_, imu_src_;  ///< one sender per stream (source_lock.hpp)
  UdpSource from_;
  std::uint64_t last_refused_points_{0}, last_refused_imu_{0}, points_changes_{0};
  int point_port_{56301}, imu_port_{56401};
  double frame_period_{0.1}, poll_period_{0.002}, acc_scale_{9.80665};
  bool check_crc_{true};
  int max_frame_points_{500000};
  double max_frame_open_{1.0}, max_clock_jump_{1.0};
  std::uint64_t offset_epoch_{0};
  std::int64_t prev_offset_{0}, last_stamp_{0};
  SequenceStats last_;  ///< counters at the previous report: warnings are about the last period
  std::uint64_t last_late_{0}, last_overflow_{0}, last_bad_{0}, last_clock_{0}, last_packets_{0},
      last_frames_{0};
  UdpSocket points_sock_, imu_sock_;
  LivoxFrameAssembler assembler_;
  std::optional<std::int64_t> offset_;
  std::vector<std::uint8_t> buf_;
  std::map<std::string, std::uint64_t> count_;
  Publisher<sensor_msgs::msg::PointCloud2> cloud_pub_;
  Publisher<sensor_msgs::msg::Imu> imu_pub_;
};

}  // namespace peral::lidar_ingest

PERAL_REGISTER_COMPONENT(peral::lidar_ingest::Mid360Component, "mid360",
                         "Livox Mid-360 UDP driver (SDK2 point/IMU packets) -> lidar/raw, imu")
