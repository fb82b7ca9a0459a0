#pragma once
// The board side of an emulated serial link: a pseudo-terminal in raw mode whose slave is
// reachable under a fixed path (a symlink), so serial_drive opens it like a USB adapter.
#include <string>

#include "peral/controller/serial_port.hpp"

namespace peral::controller {

class PseudoTerminal {
 public:
  PseudoTerminal() = default;
  ~PseudoTerminal() { close(); }
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  /// Opens a pty and links `link` to its slave. False + `error` on failure.
  bool open(const std::string& link, std::string* error);
  /// Closes the master and removes the link.
  void close();
  /// The master end (non-blocking): reads what the other side wrote, writes what it reads.
  SerialPort& master() { return master_; }

 private:
  SerialPort master_;
  std::string link_;
};

}  // namespace peral::controller
