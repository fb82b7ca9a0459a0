// serial_drive: the real drive-unit driver. Sends drive/wheels as WHEEL_CMD frames over a serial
// port (protocol in peral/controller/serial_protocol.hpp) and publishes the WHEEL_FB wheel-speed
// feedback frames on drive/feedback (WheelCommand: left/right = measured [rad/s], mode = status).
// Holds the wheels at zero when drive/wheels goes quiet.
#include <algorithm>
#include <cmath>

#include "peral/component.hpp"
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
    ctx.param("baud", baud_, "Baud rate (9600 .. 921600)", "baud");
    ctx.param("command_timeout", timeout_, "Send zero wheels when drive/wheels is older than this", "s");
    ctx.param("max_wheel_speed", max_speed_, "Clamp on the wheel speeds sent", "rad/s");
    ctx.param("poll_rate", poll_rate_, "Feedback read rate", "Hz");
    ctx.param("feedback_topic", feedback_topic_, "Topic of the measured wheel speeds");
    if (!(poll_rate_ > 0.0 && poll_rate_ <= 2000.0)) ctx.fail_param("poll_rate", "must be in (0, 2000] Hz");
    if (!(timeout_ > 0.0)) ctx.fail_param("command_timeout", "must be > 0 s");
    fb_pub_ = ctx.publish<peral::msg::WheelCommand>(feedback_topic_, Qos::sensor(20));
    ctx.subscribe<peral::msg::WheelCommand>("drive/wheels", [this](const std::shared_ptr<const peral::msg::WheelCommand>& m) {
      last_cmd_ = ctx_->now();
      has_cmd_ = true;
      send(m->left(), m->right(), m->mode());
    });
    ctx.timer(1.0 / poll_rate_, [this] { poll(); });
    if (ctx.dry_run()) return;
    std::string err;
    if (!port_.open(device_, baud_, &err)) ctx.fail_param("device", err);
  }

  void stop() override {
    send(0.0, 0.0, 0);
    port_.close();
  }

 private:
  void send(double left, double right, std::uint8_t mode) {
    if (!port_.is_open()) return;
    WheelFrame f;
    f.type = kWheelCmd;
    f.seq = seq_++;
    auto clamp = [this](double u) { return std::isfinite(u) ? std::clamp(u, -max_speed_, max_speed_) : 0.0; };
    f.left = static_cast<float>(clamp(left));
    f.right = static_cast<float>(clamp(right));
    if (!std::isfinite(left) || !std::isfinite(right)) f.left = f.right = 0.0f;
    f.flags = mode;
    const auto bytes = encode(f);
    if (!port_.write_all(bytes.data(), bytes.size())) ++write_errors_;
    last_sent_ = ctx_->now();
  }

  void poll() {
    const Time now = ctx_->now();
    // Watchdog: no fresh command -> zero wheels, repeated at >= 10 Hz so the board's own timeout holds.
    if ((!has_cmd_ || (now - last_cmd_).sec() > timeout_) && (now - last_sent_).sec() >= 0.1) send(0.0, 0.0, 0);
    std::uint8_t buf[512];
    for (int i = 0; i < 16; ++i) {
      const long n = port_.read_some(buf, sizeof buf);
      if (n <= 0) break;
      for (const WheelFrame& f : decoder_.feed(buf, static_cast<std::size_t>(n))) {
        if (f.type != kWheelFeedback) continue;
        peral::msg::WheelCommand m;
        m.header(make_header(now, "base"));
        m.left(f.left);
        m.right(f.right);
        m.mode(f.flags);
        fb_pub_.publish(std::move(m));
      }
    }
    if ((now - last_report_).sec() >= 1.0) {
      last_report_ = now;
      const auto& c = decoder_.counters();
      ctx_->report(write_errors_ ? DiagLevel::Warn : DiagLevel::Ok, "serial drive on " + device_,
                   {{"frames_rx", static_cast<double>(c.frames)},
                    {"crc_errors", static_cast<double>(c.crc_errors)},
                    {"bad_length", static_cast<double>(c.bad_length)},
                    {"skipped_bytes", static_cast<double>(c.skipped_bytes)},
                    {"write_errors", static_cast<double>(write_errors_)},
                    {"frames_tx", static_cast<double>(seq_)}});
    }
  }

  Context* ctx_{nullptr};
  std::string device_, feedback_topic_{"drive/feedback"};
  int baud_{115200};
  double timeout_{0.2}, max_speed_{20.0}, poll_rate_{200.0};
  SerialPort port_;
  FrameDecoder decoder_;
  Publisher<peral::msg::WheelCommand> fb_pub_;
  Time last_cmd_{}, last_sent_{}, last_report_{};
  bool has_cmd_{false};
  std::uint16_t seq_{0};
  std::uint64_t write_errors_{0};
};

}  // namespace peral::controller

PERAL_REGISTER_COMPONENT(peral::controller::SerialDriveComponent, "serial_drive",
                         "Drive-unit serial driver: drive/wheels -> framed CRC16 serial commands, wheel-speed feedback")
