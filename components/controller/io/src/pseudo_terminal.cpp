#include "peral/controller/pseudo_terminal.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace peral::controller {

bool PseudoTerminal::open(const std::string& link, std::string* error) {
  close();
  int master = -1, slave = -1;
  char name[256];
  if (openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    if (error) *error = std::string("openpty failed: ") + std::strerror(errno);
    return false;
  }
  termios tio{};
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);  // the link carries binary frames: no line discipline on either end
  tcsetattr(slave, TCSANOW, &tio);
  ::close(slave);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  master_.adopt(master);
  std::error_code ec;
  std::filesystem::remove(link, ec);
  std::filesystem::create_symlink(name, link, ec);
  if (ec) {
    if (error) *error = "cannot create symlink " + link + " -> " + name + ": " + ec.message();
    master_.close();
    return false;
  }
  link_ = link;
  return true;
}

void PseudoTerminal::close() {
  master_.close();
  if (link_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(link_, ec);
  link_.clear();
}

}  // namespace peral::controller
