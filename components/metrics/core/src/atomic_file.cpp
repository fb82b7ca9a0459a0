#include "peral/metrics/atomic_file.hpp"

#include <fstream>
#include <sstream>

namespace peral::metrics {

bool read_file(const std::string& path, std::string& content, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (why) *why = "cannot open " + path;
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  content = ss.str();
  return true;
}

}  // namespace peral::metrics
