#include "peral/lidar_ingest/livox_packet.hpp"

#include <array>
#include <cmath>
#include <cstring>

namespace peral::lidar_ingest::livox {
namespace {

template <class T>
T rd(const std::uint8_t* p) {  // little-endian load (the host is little-endian too)
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <class T>
void wr(std::vector<std::uint8_t>& b, std::size_t off, T v) {
  std::memcpy(b.data() + off, &v, sizeof(T));
}

std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

std::size_t sample_size(std::uint8_t type) {
  switch (type) {
    case kImu:
      return 24;
    case kCartesianHigh:
      return 14;
    case kCartesianLow:
      return 8;
    case kSpherical:
      return 10;
    default:
      return 0;
  }
}

LivoxPacket fail(LivoxPacket p, std::string why) {
  p.ok = false;
  p.why = std::move(why);
  p.points.clear();
  p.imu.clear();
  return p;
}

void write_header(std::vector<std::uint8_t>& b, const LivoxHeader& h) {
  b[0] = h.version;
  wr<std::uint16_t>(b, 1, static_cast<std::uint16_t>(b.size()));
  wr<std::uint16_t>(b, 3, h.time_interval);
  wr<std::uint16_t>(b, 5, h.dot_num);
  wr<std::uint16_t>(b, 7, h.udp_cnt);
  b[9] = h.frame_cnt;
  b[10] = h.data_type;
  b[11] = h.time_type;
  wr<std::uint64_t>(b, 28, h.timestamp);
  wr<std::uint32_t>(b, 24, crc32(b.data() + 28, b.size() - 28));
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  static const auto table = make_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

LivoxPacket parse(const std::uint8_t* d, std::size_t n, bool check_crc) {
  LivoxPacket p;
  if (d == nullptr || n < kHeaderSize) return fail(p, "short");
  auto& h = p.header;
  h.version = d[0];
  h.length = rd<std::uint16_t>(d + 1);
  h.time_interval = rd<std::uint16_t>(d + 3);
  h.dot_num = rd<std::uint16_t>(d + 5);
  h.udp_cnt = rd<std::uint16_t>(d + 7);
  h.frame_cnt = d[9];
  h.data_type = d[10];
  h.time_type = d[11];
  h.crc32 = rd<std::uint32_t>(d + 24);
  h.timestamp = rd<std::uint64_t>(d + 28);
  if (h.version != 0) return fail(p, "version");
  if (h.length != n) return fail(p, "length");
  const std::size_t ss = sample_size(h.data_type);
  if (ss == 0) return fail(p, "data_type");
  if (kHeaderSize + static_cast<std::size_t>(h.dot_num) * ss > n) return fail(p, "truncated");
  if (check_crc && crc32(d + 28, n - 28) != h.crc32) return fail(p, "crc");
  const std::uint8_t* s = d + kHeaderSize;
  if (h.data_type == kImu) {
    for (std::size_t i = 0; i < h.dot_num; ++i, s += ss) {
      LivoxImu m{};
      m.t_ns = h.timestamp;
      for (int k = 0; k < 3; ++k) {
        m.gyro[k] = rd<float>(s + 4 * k), m.acc[k] = rd<float>(s + 12 + 4 * k);
        if (!std::isfinite(m.gyro[k]) || !std::isfinite(m.acc[k])) return fail(p, "imu_nonfinite");
      }
      p.imu.push_back(m);
    }
    p.ok = true;
    return p;
  }
  p.points.reserve(h.dot_num);
  // Samples are equally spaced over time_interval (0.1 us units), the first at `timestamp`.
  const double dt_ns = h.dot_num > 1 ? h.time_interval * 100.0 / (h.dot_num - 1) : 0.0;
  for (std::size_t i = 0; i < h.dot_num; ++i, s += ss) {
    LivoxPoint q{};
    if (h.data_type == kCartesianHigh) {
      // [mm] -> [m]; |coordinate| < 2^24 mm (16.7 km) is exact in float
      q.x = static_cast<float>(rd<std::int32_t>(s)) * 1e-3f,
      q.y = static_cast<float>(rd<std::int32_t>(s + 4)) * 1e-3f,
      q.z = static_cast<float>(rd<std::int32_t>(s + 8)) * 1e-3f;
      q.reflectivity = s[12], q.tag = s[13];
    } else if (h.data_type == kCartesianLow) {
      q.x = rd<std::int16_t>(s) * 1e-2f, q.y = rd<std::int16_t>(s + 2) * 1e-2f,
      q.z = rd<std::int16_t>(s + 4) * 1e-2f;
      q.reflectivity = s[6], q.tag = s[7];
    } else {  // spherical: depth [mm], zenith theta and azimuth phi [0.01 deg]
      const double r = rd<std::uint32_t>(s) * 1e-3;
      const double th = rd<std::uint16_t>(s + 4) * 0.01 * M_PI / 180,
                   ph = rd<std::uint16_t>(s + 6) * 0.01 * M_PI / 180;
      q.x = static_cast<float>(r * std::sin(th) * std::cos(ph));
      q.y = static_cast<float>(r * std::sin(th) * std::sin(ph));
      q.z = static_cast<float>(r * std::cos(th));
      q.reflectivity = s[8], q.tag = s[9];
    }
    q.t_ns = h.timestamp + static_cast<std::uint64_t>(std::llround(dt_ns * static_cast<double>(i)));
    p.points.push_back(q);
  }
  p.ok = true;
  return p;
}

std::vector<std::uint8_t> encode_points(LivoxHeader h, const std::vector<LivoxPoint>& pts) {
  h.data_type = kCartesianHigh;
  h.dot_num = static_cast<std::uint16_t>(pts.size());
  std::vector<std::uint8_t> b(kHeaderSize + pts.size() * 14, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::size_t o = kHeaderSize + i * 14;
    wr<std::int32_t>(b, o, static_cast<std::int32_t>(std::lround(pts[i].x * 1000.0)));
    wr<std::int32_t>(b, o + 4, static_cast<std::int32_t>(std::lround(pts[i].y * 1000.0)));
    wr<std::int32_t>(b, o + 8, static_cast<std::int32_t>(std::lround(pts[i].z * 1000.0)));
    b[o + 12] = pts[i].reflectivity;
    b[o + 13] = pts[i].tag;
  }
  write_header(b, h);
  return b;
}

std::vector<std::uint8_t> encode_imu(LivoxHeader h, const LivoxImu& m) {
  h.data_type = kImu;
  h.dot_num = 1;
  std::vector<std::uint8_t> b(kHeaderSize + 24, 0);
  for (int k = 0; k < 3; ++k)
    wr<float>(b, kHeaderSize + 4 * k, m.gyro[k]), wr<float>(b, kHeaderSize + 12 + 4 * k, m.acc[k]);
  write_header(b, h);
  return b;
}

}  // namespace peral::lidar_ingest::livox
