#include "peral/util/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace peral::util {

bool write_atomically(const std::string& path, const std::function<bool(std::ostream&)>& writer,
                      std::string* why) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const std::string& msg) {
    std::remove(tmp.c_str());
    if (why) *why = msg;
    return false;
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return fail("cannot open '" + tmp + "' for writing: " + std::strerror(errno));
    if (!writer(out)) return fail("writing '" + path + "' failed");
    out.flush();
    if (!out) return fail("writing '" + tmp + "' failed: " + std::strerror(errno));
  }
  // fsync so that the rename never exposes a file whose data is still only in the page cache.
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return fail("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno));
  return true;
}

bool write_file_atomic(const std::string& path, const std::string& content, std::string* why) {
  return write_atomically(
      path,
      [&](std::ostream& out) {
        return static_cast<bool>(
            out.write(content.data(), static_cast<std::streamsize>(content.size())));
      },
      why);
}

}  // namespace peral::util
