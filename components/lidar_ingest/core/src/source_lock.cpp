#include "peral/lidar_ingest/source_lock.hpp"

namespace peral::lidar_ingest {

std::string UdpSource::str() const {
  return std::to_string(ip >> 24) + "." + std::to_string((ip >> 16) & 255) + "." +
         std::to_string((ip >> 8) & 255) + "." + std::to_string(ip & 255) + ":" +
         std::to_string(port);
}

std::optional<std::uint32_t> parse_ipv4(const std::string& s) {
  std::uint32_t ip = 0;
  int parts = 0;
  std::size_t i = 0;
  while (parts < 4) {
    std::uint32_t v = 0;
    std::size_t digits = 0;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9' && digits < 4; ++i, ++digits)
      v = v * 10 + static_cast<std::uint32_t>(s[i] - '0');
    if (digits == 0 || digits > 3 || v > 255) return std::nullopt;
    ip = ip << 8 | v;
    if (++parts < 4) {
      if (i >= s.size() || s[i] != '.') return std::nullopt;
      ++i;
    }
  }
  if (i != s.size()) return std::nullopt;
  return ip;
}

bool SourceLock::accept(const UdpSource& from, std::int64_t host_ns, bool can_lock) {
  const bool wanted = !cfg_.sensor_ip || from.ip == *cfg_.sensor_ip;
  const bool ours = wanted && (!locked_ || *locked_ == from);
  if (ours && !can_lock) return true;  // a bad packet from the stream's sender (or no lock yet)
  const bool silent =
      locked_ && static_cast<double>(host_ns - last_heard_ns_) > cfg_.relock_after * 1e9;
  if (can_lock && (ours || (wanted && silent))) {
    if (!ours) ++st_.changes;
    locked_ = from;
    last_heard_ns_ = host_ns;
    ++st_.accepted;
    return true;
  }
  refused_ = from;
  ++st_.refused;
  return false;
}

}  // namespace peral::lidar_ingest
