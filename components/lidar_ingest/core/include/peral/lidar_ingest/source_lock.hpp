#pragma once
// Which sender a UDP stream belongs to. A Mid-360 sends each stream from one address and port;
// datagrams from anyone else on the network (a second sensor, a replay tool, a spoofer, another
// driver's sender on a shared machine) would interleave their udp_cnt and timestamps with the
// sensor's and turn into lost packets, late points and wrong frames. So each stream (points,
// IMU: the driver picks the lock by the packet's data type, as the two may share a host port)
// locks onto one sender address and port: the first valid packet's, from `sensor_ip` only when
// that is set. Datagrams from another sender are refused and counted. When the locked sender
// has been silent for `relock_after`, the next sender takes over (a sensor replaced, or rebooted
// onto a new port).
#include <cstdint>
#include <optional>
#include <string>

namespace peral::lidar_ingest {

/// An IPv4 sender: address (host byte order) and UDP port.
struct UdpSource {
  std::uint32_t ip{0};
  std::uint16_t port{0};
  bool operator==(const UdpSource& o) const { return ip == o.ip && port == o.port; }
  std::string str() const;  ///< "a.b.c.d:port"
};

/// Parse "a.b.c.d" (host byte order); nullopt if it is not a dotted IPv4 address.
std::optional<std::uint32_t> parse_ipv4(const std::string& s);

struct SourceLockConfig {
  std::optional<std::uint32_t> sensor_ip;  ///< lock only onto this address; none: any
  double relock_after{2.0};                ///< [s] silence of the locked sender before another
};

struct SourceLockStats {
  std::uint64_t accepted{0}, refused{0}, changes{0};  ///< changes: relocks after silence
};

class SourceLock {
 public:
  explicit SourceLock(SourceLockConfig cfg = {}) : cfg_(cfg) {}
  /// true: the datagram is from the stream's sender (locking onto it if there is none yet).
  /// `can_lock` false (a datagram that did not parse): judged against the lock as it is, but it
  /// never takes the lock or counts as the locked sender being heard.
  bool accept(const UdpSource& from, std::int64_t host_ns, bool can_lock = true);
  const std::optional<UdpSource>& locked() const { return locked_; }
  const std::optional<UdpSource>& last_refused() const { return refused_; }
  const SourceLockStats& stats() const { return st_; }

 private:
  SourceLockConfig cfg_;
  std::optional<UdpSource> locked_, refused_;
  std::int64_t last_heard_ns_{0};
  SourceLockStats st_;
};

}  // namespace peral::lidar_ingest
