#pragma once
// Tiny PCD v0.7 reader (ascii or binary, float32 x/y/z fields) for tests; errors name the file.
#include <Eigen/Core>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace peral::odom::test {

inline std::vector<Eigen::Vector3f> read_pcd_xyz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::string> fields;
  std::vector<int> sizes;
  std::vector<char> types;
  std::size_t points = 0;
  std::string line, data;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "FIELDS") for (std::string f; ss >> f;) fields.push_back(f);
    else if (key == "SIZE") for (int s; ss >> s;) sizes.push_back(s);
    else if (key == "TYPE") for (char t; ss >> t;) types.push_back(t);
    else if (key == "POINTS") ss >> points;
    else if (key == "DATA") { ss >> data; break; }
  }
  if (fields.size() != sizes.size() || fields.size() != types.size())
    throw std::runtime_error(path + ": FIELDS/SIZE/TYPE disagree");
  int off[3] = {-1, -1, -1}, step = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    for (int a = 0; a < 3; ++a)
      if (fields[i] == std::string(1, "xyz"[a])) {
        if (sizes[i] != 4 || types[i] != 'F') throw std::runtime_error(path + ": field " + fields[i] + " not float32");
        off[a] = step;
      }
    step += sizes[i];
  }
  if (off[0] < 0 || off[1] < 0 || off[2] < 0) throw std::runtime_error(path + ": missing x/y/z field");
  std::vector<Eigen::Vector3f> out;
  out.reserve(points);
  if (data == "binary") {
    std::vector<char> buf(points * static_cast<std::size_t>(step));
    if (!in.read(buf.data(), static_cast<std::streamsize>(buf.size())))
      throw std::runtime_error(path + ": truncated binary data");
    for (std::size_t i = 0; i < points; ++i) {
      Eigen::Vector3f p;
      for (int a = 0; a < 3; ++a) std::memcpy(&p[a], buf.data() + i * step + off[a], 4);
      if (p.allFinite()) out.push_back(p);
    }
  } else if (data == "ascii") {
    std::vector<int> col(3);
    for (int a = 0; a < 3; ++a)
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (fields[i] == std::string(1, "xyz"[a])) col[a] = static_cast<int>(i);
    while (std::getline(in, line) && out.size() < points) {
      std::istringstream ss(line);
      std::vector<float> v;
      for (float x; ss >> x;) v.push_back(x);
      if (v.size() < fields.size()) continue;
      out.emplace_back(v[col[0]], v[col[1]], v[col[2]]);
    }
  } else {
    throw std::runtime_error(path + ": unsupported DATA '" + data + "'");
  }
  return out;
}

}  // namespace peral::odom::test
