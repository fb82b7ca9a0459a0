#pragma once
// PERAL drive serial protocol (host <-> drive-unit motor board), little endian:
//
//   0xA5 0x5A | type u8 | len u8 | payload[len] | crc u16
//
// crc = CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor) over type, len
// and payload. len <= 64. Types:
//   0x01 WHEEL_CMD  host -> drive: seq u16, left f32 [rad/s], right f32 [rad/s], mode u8
//   (WheelCommand MODE_*) 0x02 HEARTBEAT  host -> drive: seq u16, 0.0 f32, 0.0 f32, host state u8
//   (HostState), >= 10 Hz 0x81 WHEEL_FB   drive -> host: seq u16, left f32 [rad/s], right f32
//   [rad/s] (measured), status u8
// The drive must stop its wheels within 200 ms of the last valid WHEEL_CMD (the host sends zero
// commands at >= 10 Hz while idle). The full contract: components/controller/SERIAL_PROTOCOL.md.
// The decoder resynchronises after any corrupt, truncated or oversized frame by rescanning from
// the byte after the false sync (so a real frame hidden behind noise that looked like a header is
// still found), refuses non-finite wheel speeds, and counts why. It holds at most one frame of
// bytes.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace peral::controller {

inline constexpr std::uint8_t kSync1 = 0xA5, kSync2 = 0x5A;
inline constexpr std::uint8_t kWheelCmd = 0x01, kHeartbeat = 0x02, kWheelFeedback = 0x81;
/// HEARTBEAT's state byte: what the host is doing, so the board can log or signal it.
enum class HostState : std::uint8_t { Idle = 0, Driving = 1, Reconnected = 2 };
inline constexpr std::size_t kMaxPayload = 64;

struct WheelFrame {
  std::uint8_t type{kWheelCmd};
  std::uint16_t seq{0};
  float left{0.0f};       ///< [rad/s]
  float right{0.0f};      ///< [rad/s]
  std::uint8_t flags{0};  ///< mode (command) or status (feedback)
};

std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0xFFFF);
/// Complete frame bytes for `f`.
std::vector<std::uint8_t> encode(const WheelFrame& f);

class FrameDecoder {
 public:
  struct Counters {
    std::uint64_t frames{0}, crc_errors{0}, bad_length{0}, unknown_type{0}, bad_value{0},
        skipped_bytes{0};
  };
  /// Feed bytes; returns the frames completed by them, in order.
  std::vector<WheelFrame> feed(const std::uint8_t* data, std::size_t n);
  const Counters& counters() const { return c_; }

 private:
  void drain(std::vector<WheelFrame>& out);
  void drop(std::size_t n) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n));
  }
  std::vector<std::uint8_t>
      buf_;  ///< bytes from a candidate sync on (< one whole frame after drain)
  Counters c_;
};

}  // namespace peral::controller
