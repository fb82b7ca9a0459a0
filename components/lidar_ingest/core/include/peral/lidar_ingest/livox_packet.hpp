#pragma once
// Livox SDK2 (Mid-360) point-cloud / IMU UDP packet: 36-byte little-endian header followed by
// `dot_num` samples. Documented in the Livox Mid-360 communication protocol ("Point Cloud & IMU
// Data Protocol"). Parsing is bounds-checked; malformed packets return a reason.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace peral::lidar_ingest {

struct LivoxHeader {
  std::uint8_t version{0};
  std::uint16_t length{0};         ///< [bytes] whole UDP payload
  std::uint16_t time_interval{0};  ///< [0.1 us] last point time minus first point time
  std::uint16_t dot_num{0};
  std::uint16_t udp_cnt{0};
  std::uint8_t frame_cnt{0};
  std::uint8_t data_type{
      0};  ///< 0 IMU, 1 cartesian 32-bit [mm], 2 cartesian 16-bit [10 mm], 3 spherical
  std::uint8_t time_type{0};   ///< 0 since power-on, 1 PTP, 2 GPS
  std::uint32_t crc32{0};      ///< CRC-32 of timestamp + data
  std::uint64_t timestamp{0};  ///< [ns] time of the first sample
};

struct LivoxPoint {
  float x, y, z;  ///< [m]
  std::uint8_t reflectivity, tag;
  std::uint64_t t_ns;  ///< [ns] sample time (header timestamp + its share of time_interval)
};

struct LivoxImu {
  std::uint64_t t_ns;
  float gyro[3];  ///< [rad/s]
  float acc[3];   ///< [g]
};

struct LivoxPacket {
  bool ok{false};
  std::string
      why;  ///< reason when !ok: short, truncated, length, version, data_type, crc, imu_nonfinite
  LivoxHeader header;
  std::vector<LivoxPoint> points;
  std::vector<LivoxImu> imu;
};

namespace livox {
constexpr std::size_t kHeaderSize = 36;
constexpr std::uint8_t kImu = 0, kCartesianHigh = 1, kCartesianLow = 2, kSpherical = 3;
/// Standard CRC-32 (IEEE 802.3, reflected, init/xorout 0xFFFFFFFF).
std::uint32_t crc32(const std::uint8_t* data, std::size_t n);
/// Parse one datagram. `check_crc`: verify the header crc32 over timestamp + data (on by default:
/// without it a corrupted datagram becomes points). IMU samples must be finite.
LivoxPacket parse(const std::uint8_t* data, std::size_t n, bool check_crc = true);
/// Encode (for tests and replay tools): header fields taken from `h`, length/dot_num/crc computed.
std::vector<std::uint8_t> encode_points(LivoxHeader h, const std::vector<LivoxPoint>& pts);
std::vector<std::uint8_t> encode_imu(LivoxHeader h, const LivoxImu& imu);
}  // namespace livox

}  // namespace peral::lidar_ingest
