#include "peral/controller/serial_protocol.hpp"

#include <cmath>
#include <cstring>

namespace peral::controller {

namespace {
void put_u16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_f32(std::vector<std::uint8_t>& b, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>((u >> (8 * i)) & 0xFF));
}
float get_f32(const std::uint8_t* p) {
  const std::uint32_t u =
      p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
constexpr std::size_t kWheelPayload = 11;
}  // namespace

std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n, std::uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= static_cast<std::uint16_t>(data[i]) << 8;
    for (int b = 0; b < 8; ++b)
      crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

std::vector<std::uint8_t> encode(const WheelFrame& f) {
  std::vector<std::uint8_t> b{kSync1, kSync2, f.type, static_cast<std::uint8_t>(kWheelPayload)};
  put_u16(b, f.seq);
  put_f32(b, f.left);
  put_f32(b, f.right);
  b.push_back(f.flags);
  put_u16(b, crc16_ccitt(b.data() + 2, b.size() - 2));
  return b;
}

std::vector<WheelFrame> FrameDecoder::feed(const std::uint8_t* data, std::size_t n) {
  std::vector<WheelFrame> out;
  for (std::size_t i = 0; i < n; ++i) {
    buf_.push_back(data[i]);
    drain(out);
  }
  return out;
}

// Decode every whole frame at the front of buf_. A failed candidate loses only its first byte.
void FrameDecoder::drain(std::vector<WheelFrame>& out) {
  for (;;) {
    if (buf_.empty()) return;
    if (buf_[0] != kSync1 || (buf_.size() >= 2 && buf_[1] != kSync2)) {
      ++c_.skipped_bytes;
      drop(1);
      continue;
    }
    if (buf_.size() < 4) return;
    const std::size_t len = buf_[3], total = 4 + len + 2;
    if (len > kMaxPayload) {
      ++c_.bad_length;
      drop(1);
      continue;
    }
    if (buf_.size() < total) return;
    const std::uint16_t crc = crc16_ccitt(buf_.data() + 2, 2 + len);
    if (crc != static_cast<std::uint16_t>(buf_[4 + len] | buf_[5 + len] << 8)) {
      ++c_.crc_errors;
      drop(1);
      continue;
    }
    const std::uint8_t type = buf_[2];
    const std::uint8_t* p = buf_.data() + 4;
    if ((type != kWheelCmd && type != kHeartbeat && type != kWheelFeedback) ||
        len != kWheelPayload) {
      ++c_.unknown_type;  // a well-formed frame of another kind: skip it whole
      drop(total);
      continue;
    }
    WheelFrame f;
    f.type = type;
    f.seq = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
    f.left = get_f32(p + 2);
    f.right = get_f32(p + 6);
    f.flags = p[10];
    drop(total);
    if (!std::isfinite(f.left) || !std::isfinite(f.right)) {
      ++c_.bad_value;
      continue;
    }
    ++c_.frames;
    out.push_back(f);
  }
}

}  // namespace peral::controller
