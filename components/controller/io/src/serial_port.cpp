#include "peral/controller/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace peral::controller {

namespace {
speed_t to_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}
}  // namespace

bool SerialPort::open(const std::string& device, int baud, std::string* error) {
  close();
  const speed_t sp = to_speed(baud);
  if (sp == B0) {
    if (error) *error = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    if (error) *error = "cannot open '" + device + "': " + std::strerror(errno);
    return false;
  }
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    if (error) *error = "'" + device + "' is not a serial device: " + std::strerror(errno);
    close();
    return false;
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, sp);
  cfsetospeed(&tio, sp);
  if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
    if (error) *error = "cannot configure '" + device + "': " + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  int waits = 0;
  while (done < n && fd_ >= 0) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
    } else if (w < 0 && (errno == EAGAIN || errno == EINTR) && waits++ < 10) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 2);
    } else {
      return false;
    }
  }
  return done == n;
}

long SerialPort::read_some(std::uint8_t* buf, std::size_t cap) {
  if (fd_ < 0) return -1;
  const ssize_t r = ::read(fd_, buf, cap);
  if (r > 0) return static_cast<long>(r);
  if (r < 0) return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
  // 0 bytes: no data (VMIN = 0), or the other end is gone (a USB adapter unplugged, a pty master
  // closed) -- only poll's POLLHUP / POLLERR tells them apart.
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) return -1;
  return 0;
}

}  // namespace peral::controller
