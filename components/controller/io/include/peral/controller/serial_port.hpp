#pragma once
// Raw, non-blocking POSIX serial port (termios raw mode, 8N1, no flow control).
#include <cstddef>
#include <cstdint>
#include <string>

namespace peral::controller {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Opens `device` at `baud` (9600 .. 921600). False + `error` (with strerror) on failure.
  bool open(const std::string& device, int baud, std::string* error);
  /// Takes ownership of an open, non-blocking descriptor (e.g. a pty master).
  void adopt(int fd) {
    close();
    fd_ = fd;
  }
  void close();
  bool is_open() const { return fd_ >= 0; }
  /// Writes all bytes (retrying short writes briefly); false on error.
  bool write_all(const std::uint8_t* data, std::size_t n);
  /// Reads what is available without blocking; returns bytes read (0 if none), -1 on error or
  /// hang-up (device unplugged).
  long read_some(std::uint8_t* buf, std::size_t cap);

 private:
  int fd_{-1};
};

}  // namespace peral::controller
