// drive_board_emulator: the motor board's side of the serial link, for bench tests and the soak
// of the robot process: opens a pseudo-terminal, puts its slave behind a fixed path (`link`, as
// udev's /dev/serial/by-id gives a USB adapter), decodes WHEEL_CMD / HEARTBEAT frames, keeps the
// board's obligation (wheels to zero within `stop_timeout` of the last valid WHEEL_CMD,
// SERIAL_PROTOCOL.md) and answers with WHEEL_FB at `feedback_rate` (measured speed = a
// first-order lag of the set-point). It counts what a firmware engineer would want to know.
#include <algorithm>
#include <cmath>

#include "peral/component.hpp"
#include "peral/controller/pseudo_terminal.hpp"
#include "peral/controller/serial_protocol.hpp"

namespace peral::soak {

using namespace peral::controller;

class DriveBoardEmulatorComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.required_param(
        "link", link_,
        "Path of the symlink to the emulated board's serial port (what serial_drive opens)");
    ctx.param("feedback_rate", feedback_rate_,
              "WHEEL_FB frames per second (SERIAL_PROTOCOL.md: >= 50 Hz)", "Hz",
              Range::positive(1e3));
    ctx.param("lag", lag_, "Wheel-speed response time constant of the emulated motors", "s",
              Range{0.0, 5.0, true, true});
    ctx.param("stop_timeout", stop_timeout_,
              "Board obligation: wheels to zero this long after the last valid WHEEL_CMD", "s",
              Range::positive(1.0));
    ctx.timer(0.001, [this] { tick(); });
    ctx.timer(1.0, [this] { report(); });
    if (ctx.dry_run()) return;
    std::string err;
    if (!pty_.open(link_, &err)) ctx.fail_param("link", err);
  }

  void stop() override {
    pty_.close();
    ctx_->log().info(
        "board: {} commands, {} heartbeats, {} watchdog stops, longest command gap {:.3f} s, {} "
        "crc errors",
        commands_, heartbeats_, watchdog_stops_, max_gap_, decoder_.counters().crc_errors);
  }

 private:
  void tick() {
    if (!pty_.master().is_open()) return;
    const Time now = ctx_->now();
    std::uint8_t buf[4096];
    for (;;) {
      const long n = pty_.master().read_some(buf, sizeof buf);
      if (n <= 0) break;  // nothing more, or no serial_drive on the other end yet
      for (const WheelFrame& f : decoder_.feed(buf, static_cast<std::size_t>(n))) {
        if (f.type == kHeartbeat) {
          ++heartbeats_;
        } else if (f.type == kWheelCmd) {
          if (commands_ > 0) max_gap_ = std::max(max_gap_, (now - last_cmd_).sec());
          ++commands_;
          last_cmd_ = now;
          set_l_ = std::isfinite(f.left) ? f.left : 0.0;
          set_r_ = std::isfinite(f.right) ? f.right : 0.0;
          stopped_ = false;
        }
      }
    }
    if (commands_ > 0 && !stopped_ &&
        (now - last_cmd_).sec() > stop_timeout_) {  // the board's watchdog
      set_l_ = set_r_ = 0.0;
      stopped_ = true;
      ++watchdog_stops_;
    }
    const double dt = last_tick_.ns ? (now - last_tick_).sec() : 0.0;
    last_tick_ = now;
    const double a = 1.0 - std::exp(-dt / lag_);
    meas_l_ += a * (set_l_ - meas_l_);
    meas_r_ += a * (set_r_ - meas_r_);
    if ((now - last_fb_).sec() >= 1.0 / feedback_rate_) {
      last_fb_ = now;
      const auto bytes = encode(
          {kWheelFeedback, fb_seq_++, static_cast<float>(meas_l_), static_cast<float>(meas_r_), 0});
      if (!pty_.master().write_all(bytes.data(), bytes.size())) ++write_errors_;
    }
  }

  void report() {
    ctx_->report(DiagLevel::Ok, "drive board emulator on " + link_,
                 {{"commands", double(commands_)},
                  {"heartbeats", double(heartbeats_)},
                  {"watchdog_stops", double(watchdog_stops_)},
                  {"max_command_gap", max_gap_},
                  {"crc_errors", double(decoder_.counters().crc_errors)},
                  {"write_errors", double(write_errors_)}});
  }

  Context* ctx_{nullptr};
  std::string link_;
  double feedback_rate_{50.0}, lag_{0.05}, stop_timeout_{0.2};
  controller::PseudoTerminal pty_;
  FrameDecoder decoder_;
  Time last_cmd_{}, last_fb_{}, last_tick_{};
  double set_l_{0}, set_r_{0}, meas_l_{0}, meas_r_{0}, max_gap_{0};
  bool stopped_{false};
  std::uint16_t fb_seq_{0};
  std::uint64_t commands_{0}, heartbeats_{0}, watchdog_stops_{0}, write_errors_{0};
};

}  // namespace peral::soak

PERAL_REGISTER_COMPONENT(peral::soak::DriveBoardEmulatorComponent, "drive_board_emulator",
                         "Motor-board side of the serial link on a pty (bench tests, robot soak)")
