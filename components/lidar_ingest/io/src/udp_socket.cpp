#include "peral/lidar_ingest/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace peral::lidar_ingest {

UdpSocket::~UdpSocket() {
  close();
}
UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(o.fd_), port_(o.port_) {
  o.fd_ = -1;
}
UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    port_ = o.port_;
    o.fd_ = -1;
  }
  return *this;
}

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool UdpSocket::bind(const std::string& ip, std::uint16_t port, std::string* why) {
  close();
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) {
    if (why) *why = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  // No SO_REUSEADDR: on a UDP socket it lets a second process bind the same port and share
  // (or take) the datagrams, which on one machine silently mixed two soaks' sensor streams.
  int rcvbuf = 8 << 20;  // a 10 Hz Mid-360 bursts ~2 MB/s; keep a few frames of slack
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL, 0) | O_NONBLOCK);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, ip.c_str(), &a.sin_addr) != 1) {
    if (why) *why = "bad IPv4 address '" + ip + "'";
    close();
    return false;
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    if (why) *why = "bind " + ip + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return false;
  }
  socklen_t len = sizeof(a);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  return true;
}

bool UdpSocket::receive(std::vector<std::uint8_t>& buf, std::uint32_t* from_ip,
                        std::uint16_t* from_port) {
  if (fd_ < 0) return false;
  buf.resize(65536);
  sockaddr_in src{};
  socklen_t len = sizeof(src);
  const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), MSG_DONTWAIT,
                               reinterpret_cast<sockaddr*>(&src), &len);
  if (n < 0) {
    buf.clear();
    return false;
  }
  if (from_ip) *from_ip = ntohl(src.sin_addr.s_addr);
  if (from_port) *from_port = ntohs(src.sin_port);
  buf.resize(static_cast<std::size_t>(n));
  return true;
}

bool UdpSocket::send_to(const std::string& ip, std::uint16_t port,
                        const std::vector<std::uint8_t>& data) {
  if (fd_ < 0) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) return false;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, ip.c_str(), &a.sin_addr) != 1) return false;
  return ::sendto(fd_, data.data(), data.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof(a)) ==
         static_cast<ssize_t>(data.size());
}

}  // namespace peral::lidar_ingest
