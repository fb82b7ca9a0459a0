// serial_drive: the real drive-unit driver. Sends drive/wheels as WHEEL_CMD frames over a serial
// port (contract in components/controller/SERIAL_PROTOCOL.md) and publishes the WHEEL_FB
// wheel-speed feedback frames on drive/feedback (WheelCommand: left/right = measured [rad/s],
// mode = status). Holds the wheels at zero when drive/wheels goes quiet, sends a HEARTBEAT at
// `heartbeat_rate`, and survives the port disappearing: on a read/write error or hang-up it
// closes the port, retries with exponential back-off, and after reopening sends zero wheels and
// holds them for `reconnect_hold` before passing commands again.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>

#include "peral/component.hpp"
#include "peral/controller/reconnect_backoff.hpp"
#include "peral/controller/serial_port.hpp"
#include "peral/controller/serial_protocol.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"

namespace peral::controller {

class SerialDriveComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.required_param("device", device_, "Serial device of the motor board, e.g. /dev/ttyUSB0");
    ctx.param("baud", baud_, "Baud rate (9600 .. 921600)", "baud", Range::closed(9600, 921600));
    ctx.param("command_timeout", timeout_, "Send zero wheels when drive/wheels is older than this",
              "s", Range::positive(60.0));
    ctx.param("max_wheel_speed", max_speed_, "Clamp on the wheel speeds sent", "rad/s",
              Range::positive(1e3));
    ctx.param("poll_rate", poll_rate_, "Feedback read rate", "Hz", Range::positive(2000.0));
    ctx.param("feedback_topic", feedback_topic_, "Topic of the measured wheel speeds");
    ctx.param("heartbeat_rate", heartbeat_rate_,
              "HEARTBEAT frames per second (the board's liveness check of the host)", "Hz");
    ctx.param("feedback_timeout", feedback_timeout_,
              "Report the board silent (WARN) when no WHEEL_FB came for this long", "s",
              Range::positive(3600.0));
    ctx.param("reconnect_hold", reconnect_hold_,
              "After reopening a lost port: zero wheels for this long before commands pass", "s",
              Range::closed(0, 10.0));
    ctx.param("reconnect_max_interval", backoff_max_,
              "Longest wait between attempts to reopen a lost port", "s", Range::closed(0.1, 60.0));
    ctx.param("wait_for_device", wait_for_device_,
              "Start even when the device is absent and keep retrying (default: a missing device "
              "is a start error)");
    // The termios rates SerialPort::open accepts: refused here so `peral check` refuses them too.
    static constexpr int kBauds[] = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600};
    if (std::find(std::begin(kBauds), std::end(kBauds), baud_) == std::end(kBauds))
      ctx.fail_param("baud", "unsupported baud rate " + std::to_string(baud_) +
                                 "; valid: 9600, 19200, 38400, 57600, 115200, 230400, 460800, "
                                 "921600");
    if (!(heartbeat_rate_ >= 1.0 && heartbeat_rate_ <= poll_rate_))
      ctx.fail_param("heartbeat_rate", "must be in [1, poll_rate] Hz (the board expects >= 10 Hz)");
    backoff_ = ReconnectBackoff({0.1, backoff_max_, 2.0});
    fb_pub_ = ctx.publish<peral::msg::WheelCommand>(feedback_topic_, Qos::sensor(20));
    ctx.subscribe<peral::msg::WheelCommand>(
        "drive/wheels", [this](const std::shared_ptr<const peral::msg::WheelCommand>& m) {
          last_cmd_ = ctx_->now();
          has_cmd_ = true;
          if (holding(last_cmd_)) return;  // just reconnected: the poll loop sends zeros
          send(kWheelCmd, m->left(), m->right(), m->mode());
        });
    ctx.timer(1.0 / poll_rate_, [this] { poll(); });
    if (ctx.dry_run()) return;
    std::string err;
    if (!port_.open(device_, baud_, &err)) {
      if (!wait_for_device_)
        ctx.fail_param("device", err + " (set wait_for_device: true to start without it)");
      last_error_ = err;
    }
  }

  void stop() override {
    send(kWheelCmd, 0.0, 0.0, 0);
    port_.close();
  }

 private:
  bool holding(Time now) const {
    return reconnects_ > 0 && (now - reconnected_at_).sec() < reconnect_hold_;
  }

  void send(std::uint8_t type, double left, double right, std::uint8_t flags) {
    if (!port_.is_open()) return;
    WheelFrame f;
    f.type = type;
    f.seq = seq_++;
    auto clamp = [this](double u) {
      return std::isfinite(u) ? std::clamp(u, -max_speed_, max_speed_) : 0.0;
    };
    f.left = static_cast<float>(clamp(left));
    f.right = static_cast<float>(clamp(right));
    if (!std::isfinite(left) || !std::isfinite(right)) f.left = f.right = 0.0f;
    f.flags = flags;
    const auto bytes = encode(f);
    if (!port_.write_all(bytes.data(), bytes.size())) {
      ++write_errors_;
      lost(ctx_->now(), std::string("write failed: ") + std::strerror(errno));
      return;
    }
    if (type == kWheelCmd) last_sent_ = ctx_->now();
  }

  // The port failed: close it and schedule the first reopen attempt.
  void lost(Time now, const std::string& why) {
    port_.close();
    ++disconnects_;
    last_error_ = why;
    next_attempt_ = now + Time::from_sec(backoff_.next());
    ctx_->log().warn("drive board on {} lost ({}); reconnecting", device_, why);
  }

  void try_reopen(Time now) {
    if (now < next_attempt_) return;
    std::string err;
    if (!port_.open(device_, baud_, &err)) {
      last_error_ = err;
      next_attempt_ = now + Time::from_sec(backoff_.next());
      return;
    }
    backoff_.reset();
    ++reconnects_;
    reconnected_at_ = now;
    last_fb_ = now;
    ctx_->log().info("drive board on {} reconnected (#{}); wheels held at zero for {} s", device_,
                     reconnects_, reconnect_hold_);
    send(kWheelCmd, 0.0, 0.0, 0);  // the board's state is unknown: command a stop first
  }

  void poll() {
    const Time now = ctx_->now();
    if (!port_.is_open()) try_reopen(now);
    // Watchdog: no fresh command (or just reconnected) -> zero wheels, repeated at >= 10 Hz so the
    // board's own 200 ms timeout never fires while the host is alive.
    const bool stale = !has_cmd_ || (now - last_cmd_).sec() > timeout_;
    if ((stale || holding(now)) && (now - last_sent_).sec() >= 0.1) send(kWheelCmd, 0.0, 0.0, 0);
    if ((now - last_heartbeat_).sec() >= 1.0 / heartbeat_rate_) {
      last_heartbeat_ = now;
      const HostState st = holding(now) ? HostState::Reconnected
                           : stale      ? HostState::Idle
                                        : HostState::Driving;
      send(kHeartbeat, 0.0, 0.0, static_cast<std::uint8_t>(st));
    }
    read_feedback(now);
    report(now);
  }

  void read_feedback(Time now) {
    std::uint8_t buf[512];
    for (int i = 0; i < 16 && port_.is_open(); ++i) {
      const long n = port_.read_some(buf, sizeof buf);
      if (n < 0) {
        lost(now, "read failed or device hung up");
        return;
      }
      if (n == 0) break;
      for (const WheelFrame& f : decoder_.feed(buf, static_cast<std::size_t>(n))) {
        if (f.type != kWheelFeedback) continue;
        last_fb_ = now;
        peral::msg::WheelCommand m;
        m.header(make_header(now, "base"));
        m.left(f.left);
        m.right(f.right);
        m.mode(f.flags);
        fb_pub_.publish(std::move(m));
      }
    }
  }

  void report(Time now) {
    if ((now - last_report_).sec() < 1.0) return;
    last_report_ = now;
    const auto& c = decoder_.counters();
    const bool connected = port_.is_open();
    const bool silent = connected && (now - last_fb_).sec() > feedback_timeout_;
    std::string text = "serial drive on " + device_;
    if (!connected)
      text += ": disconnected (" + last_error_ + "), retrying";
    else if (silent)
      text += ": board silent (no WHEEL_FB)";
    ctx_->report(!connected                  ? DiagLevel::Error
                 : (silent || write_errors_) ? DiagLevel::Warn
                                             : DiagLevel::Ok,
                 text,
                 {{"connected", connected ? 1.0 : 0.0},
                  {"disconnects", static_cast<double>(disconnects_)},
                  {"reconnects", static_cast<double>(reconnects_)},
                  {"frames_rx", static_cast<double>(c.frames)},
                  {"crc_errors", static_cast<double>(c.crc_errors)},
                  {"bad_length", static_cast<double>(c.bad_length)},
                  {"bad_value", static_cast<double>(c.bad_value)},
                  {"unknown_type", static_cast<double>(c.unknown_type)},
                  {"skipped_bytes", static_cast<double>(c.skipped_bytes)},
                  {"write_errors", static_cast<double>(write_errors_)},
                  {"frames_tx", static_cast<double>(seq_)}});
  }

  Context* ctx_{nullptr};
  std::string device_, feedback_topic_{"drive/feedback"}, last_error_;
  int baud_{115200};
  double timeout_{0.2}, max_speed_{20.0}, poll_rate_{200.0};
  double heartbeat_rate_{10.0}, feedback_timeout_{0.5}, reconnect_hold_{0.5}, backoff_max_{2.0};
  bool wait_for_device_{false};
  SerialPort port_;
  FrameDecoder decoder_;
  ReconnectBackoff backoff_;
  Publisher<peral::msg::WheelCommand> fb_pub_;
  Time last_cmd_{}, last_sent_{}, last_report_{}, last_heartbeat_{}, last_fb_{}, next_attempt_{},
      reconnected_at_{};
  bool has_cmd_{false};
  std::uint16_t seq_{0};
  std::uint64_t write_errors_{0}, disconnects_{0}, reconnects_{0};
};

}  // namespace peral::controller

PERAL_REGISTER_COMPONENT(peral::controller::SerialDriveComponent, "serial_drive",
                         "Drive-unit serial driver: drive/wheels -> framed CRC16 serial commands + "
                         "heartbeat, wheel-speed feedback, reconnects")
