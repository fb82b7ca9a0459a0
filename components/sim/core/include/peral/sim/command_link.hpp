#pragma once
// The host -> drive-board path of drive/wheels as the real robot has it: every command reaches
// the board's firmware `latency` after it was sent (serial frame + USB transfer; the firmware's
// own loop period is modelled by the platform), carried as float32 (SERIAL_PROTOCOL.md).
// Parameters and sources: components/sim/PLATFORMS.md ("Drive as built").
#include <deque>

namespace peral::sim {

struct CommandLinkConfig {
  double latency{
      0.0025};  ///< [s] send -> firmware: 17-byte frame at 115200 baud (1.5 ms) + USB poll (1 ms)
  bool float32{true};  ///< set points travel as IEEE-754 binary32
};

struct WheelSetPoint {
  double left{0}, right{0};  ///< [rad/s]
};

class CommandLink {
 public:
  explicit CommandLink(CommandLinkConfig cfg = {}) : cfg_(cfg) {}
  /// Host sends a command at time t [s] (non-decreasing).
  void send(double t, double left, double right);
  /// The newest command that has reached the board by time t [s]; false when none arrived since
  /// the last call (the board keeps its previous set point).
  bool receive(double t, WheelSetPoint& out);
  const CommandLinkConfig& config() const { return cfg_; }

 private:
  struct Entry {
    double arrive;
    WheelSetPoint sp;
  };
  CommandLinkConfig cfg_;
  std::deque<Entry> queue_;
};

}  // namespace peral::sim
