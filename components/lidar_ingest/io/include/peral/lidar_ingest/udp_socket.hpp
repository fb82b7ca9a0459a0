#pragma once
// Non-blocking IPv4 UDP socket (receive for the driver, send for replay tools and tests).
#include <cstdint>
#include <string>
#include <vector>

namespace peral::lidar_ingest {

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Bind to ip:port (port 0 = any free port). Returns false with `why` on error, also when
  /// another socket holds the port (no SO_REUSEADDR: two drivers must not share a stream).
  bool bind(const std::string& ip, std::uint16_t port, std::string* why = nullptr);
  /// Receive one datagram; false when none is pending (never blocks). `from_ip` (host byte
  /// order) and `from_port` get its sender when given.
  bool receive(std::vector<std::uint8_t>& buf, std::uint32_t* from_ip = nullptr,
               std::uint16_t* from_port = nullptr);
  bool send_to(const std::string& ip, std::uint16_t port, const std::vector<std::uint8_t>& data);
  std::uint16_t port() const { return port_; }
  bool open() const { return fd_ >= 0; }
  void close();

 private:
  int fd_{-1};
  std::uint16_t port_{0};
};

}  // namespace peral::lidar_ingest
