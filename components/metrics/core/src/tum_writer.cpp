#include "peral/metrics/tum_writer.hpp"

#include <cstdio>
#include <sstream>

#include "peral/metrics/atomic_file.hpp"

namespace peral::metrics {

std::string to_tum(const Trajectory& traj) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char line[256];
  for (const auto& s : traj) {
    std::snprintf(line, sizeof line, "%.9f %.6f %.6f %.6f %.7f %.7f %.7f %.7f\n", s.t, s.p.x(),
                  s.p.y(), s.p.z(), s.q.x(), s.q.y(), s.q.z(), s.q.w());
    out += line;
  }
  return out;
}

bool write_tum(const std::string& path, const Trajectory& traj, std::string* why) {
  return write_file_atomic(path, to_tum(traj), why);
}

bool parse_tum(const std::string& text, Trajectory& out, std::string* why) {
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    PoseSample s;
    double qx, qy, qz, qw;
    if (!(ls >> s.t >> s.p.x() >> s.p.y() >> s.p.z() >> qx >> qy >> qz >> qw)) {
      if (why) *why = "line " + std::to_string(lineno) + ": expected 8 numbers";
      return false;
    }
    s.q = Eigen::Quaterniond(qw, qx, qy, qz);
    out.push_back(s);
  }
  return true;
}

}  // namespace peral::metrics
