#include "peral/sim/triangle_mesh.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace peral::sim {

void TriangleMesh::add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                const Eigen::Vector3f& c, Surface s) {
  const int i = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.emplace_back(i, i + 1, i + 2);
  surfaces.push_back(s);
}

void TriangleMesh::add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                            const Eigen::Vector3f& c, const Eigen::Vector3f& d, Surface s) {
  const int i = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), {a, b, c, d});
  triangles.emplace_back(i, i + 1, i + 2);
  triangles.emplace_back(i, i + 2, i + 3);
  surfaces.push_back(s);
  surfaces.push_back(s);
}

void TriangleMesh::add_box(const Eigen::Isometry3f& pose, const Eigen::Vector3f& size, Surface s) {
  const Eigen::Vector3f h = 0.5f * size;
  auto p = [&](float sx, float sy, float sz) -> Eigen::Vector3f {
    return pose * Eigen::Vector3f(sx * h.x(), sy * h.y(), sz * h.z());
  };
  add_quad(p(-1, -1, -1), p(-1, 1, -1), p(1, 1, -1), p(1, -1, -1), s);  // bottom
  add_quad(p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1), p(-1, 1, 1), s);      // top
  add_quad(p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1), p(-1, -1, 1), s);  // -y
  add_quad(p(-1, 1, -1), p(-1, 1, 1), p(1, 1, 1), p(1, 1, -1), s);      // +y
  add_quad(p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1), p(-1, 1, -1), s);  // -x
  add_quad(p(1, -1, -1), p(1, 1, -1), p(1, 1, 1), p(1, -1, 1), s);      // +x
}

void TriangleMesh::add_cylinder(const Eigen::Isometry3f& pose, float radius, float height,
                                int segments, Surface s) {
  const float step = 2.f * static_cast<float>(M_PI) / static_cast<float>(segments);
  const Eigen::Vector3f top_c = pose * Eigen::Vector3f(0, 0, height);
  const Eigen::Vector3f bot_c = pose * Eigen::Vector3f(0, 0, 0);
  for (int i = 0; i < segments; ++i) {
    const float a0 = step * static_cast<float>(i), a1 = step * static_cast<float>(i + 1);
    const Eigen::Vector3f b0 =
        pose * Eigen::Vector3f(radius * std::cos(a0), radius * std::sin(a0), 0);
    const Eigen::Vector3f b1 =
        pose * Eigen::Vector3f(radius * std::cos(a1), radius * std::sin(a1), 0);
    const Eigen::Vector3f t0 =
        pose * Eigen::Vector3f(radius * std::cos(a0), radius * std::sin(a0), height);
    const Eigen::Vector3f t1 =
        pose * Eigen::Vector3f(radius * std::cos(a1), radius * std::sin(a1), height);
    add_quad(b0, b1, t1, t0, s);
    add_triangle(top_c, t0, t1, s);
    add_triangle(bot_c, b1, b0, s);
  }
}

void TriangleMesh::add_sphere(const Eigen::Vector3f& centre, float radius, int segments, int rings,
                              Surface s) {
  auto pt = [&](int i, int j) -> Eigen::Vector3f {
    const float az =
        2.f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    const float el =
        static_cast<float>(M_PI) * (static_cast<float>(j) / static_cast<float>(rings) - 0.5f);
    return centre + radius * Eigen::Vector3f(std::cos(el) * std::cos(az),
                                             std::cos(el) * std::sin(az), std::sin(el));
  };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i)
      add_quad(pt(i, j), pt(i + 1, j), pt(i + 1, j + 1), pt(i, j + 1), s);
}

void TriangleMesh::add_ramp(const Eigen::Isometry3f& pose, float length, float width,
                            float angle_rad, Surface s) {
  const float h = length * std::tan(angle_rad), w = 0.5f * width;
  auto p = [&](float x, float y, float z) -> Eigen::Vector3f {
    return pose * Eigen::Vector3f(x, y, z);
  };
  add_quad(p(0, -w, 0), p(length, -w, h), p(length, w, h), p(0, w, 0), s);            // slope
  add_quad(p(0, -w, 0), p(0, w, 0), p(length, w, 0), p(length, -w, 0), s);            // bottom
  add_quad(p(length, -w, 0), p(length, w, 0), p(length, w, h), p(length, -w, h), s);  // back
  add_triangle(p(0, -w, 0), p(length, -w, 0), p(length, -w, h), s);
  add_triangle(p(0, w, 0), p(length, w, h), p(length, w, 0), s);
}

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3f& pose, float scale,
                          Surface s) {
  const int base = static_cast<int>(vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(pose * (scale * v));
  for (const auto& t : other.triangles) {
    triangles.emplace_back(t + Eigen::Vector3i::Constant(base));
    surfaces.push_back(s);
  }
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

namespace {

bool finish(TriangleMesh& m, std::size_t nv, std::string* why, const std::string& path) {
  for (const auto& t : m.triangles) {
    if (t.minCoeff() < 0 || static_cast<std::size_t>(t.maxCoeff()) >= nv) {
      if (why) *why = path + ": face index out of range";
      return false;
    }
  }
  if (m.triangles.empty()) {
    if (why) *why = path + ": no faces";
    return false;
  }
  m.surfaces.assign(m.triangles.size(), Surface{});
  return true;
}

void fan(TriangleMesh& m, const std::vector<int>& poly) {
  for (std::size_t k = 1; k + 1 < poly.size(); ++k)
    m.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
}

// A vertex coordinate a world mesh can have [m]: beyond it (3e38 parses as a float) the world
// transform overflows to inf and the ray caster's bounds turn into NaN.
constexpr float kMaxCoordinate = 1e5f;

bool vertex_in_bounds(float x, float y, float z) {
  return std::abs(x) <= kMaxCoordinate && std::abs(y) <= kMaxCoordinate &&
         std::abs(z) <= kMaxCoordinate;  // false for NaN too
}

// The vertex index of an OBJ face token ("i", "i/t", "i/t/n", "i//n"; negative: relative to
// the vertices so far), 0-based; -1 when it is not an index (atoi read "abc" as 0 and 1e10
// overflowed int). Positive indices are checked against the whole vertex list by finish().
long long obj_index(const std::string& tok, std::size_t nv) {
  const char* b = tok.c_str();
  const char* e = b + tok.size();
  long long idx = 0;
  auto [p, ec] = std::from_chars(b, e, idx);
  if (ec != std::errc() || (p != e && *p != '/')) return -1;
  if (idx < 0) idx += static_cast<long long>(nv) + 1;  // |idx| < 2^63: no overflow
  return idx >= 1 && idx <= std::numeric_limits<int>::max() ? idx - 1 : -1;
}

bool load_obj(std::ifstream& in, TriangleMesh& m, std::string* why, const std::string& path) {
  std::string line;
  for (std::size_t no = 1; std::getline(in, line); ++no) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      float x, y, z;
      if (!(ss >> x >> y >> z) || !vertex_in_bounds(x, y, z)) {
        if (why)
          *why = path + ":" + std::to_string(no) + ": bad vertex line (coordinates within ±1e5 m)";
        return false;
      }
      m.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::vector<int> poly;
      std::string tok;
      while (ss >> tok) {
        const long long idx = obj_index(tok, m.vertices.size());
        if (idx < 0) {
          if (why) *why = path + ":" + std::to_string(no) + ": bad face index '" + tok + "'";
          return false;
        }
        poly.push_back(static_cast<int>(idx));
      }
      fan(m, poly);
    }
  }
  return finish(m, m.vertices.size(), why, path);
}

bool load_ply(std::ifstream& in, TriangleMesh& m, std::string* why, const std::string& path) {
  std::string line;
  std::size_t nv = 0, nf = 0;
  bool ascii = false;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "format") {
      std::string f;
      ss >> f;
      ascii = (f == "ascii");
    } else if (tag == "element") {
      std::string e;
      long long n = -1;  // a count that does not parse (or "-1", which size_t took as 2^64-1)
      ss >> e >> n;
      if (n < 0) {
        if (why) *why = path + ": bad element line '" + line + "'";
        return false;
      }
      if (e == "vertex") nv = static_cast<std::size_t>(n);
      if (e == "face") nf = static_cast<std::size_t>(n);
    } else if (tag == "end_header") {
      break;
    }
  }
  if (!ascii) {
    if (why) *why = path + ": only ASCII PLY is supported (convert binary PLY to ASCII or OBJ)";
    return false;
  }
  for (std::size_t i = 0; i < nv && std::getline(in, line); ++i) {
    std::istringstream ss(line);
    float x, y, z;
    if (!(ss >> x >> y >> z) || !vertex_in_bounds(x, y, z)) {
      if (why)
        *why = path + ": bad vertex line " + std::to_string(i) + " (coordinates within ±1e5 m)";
      return false;
    }
    m.vertices.emplace_back(x, y, z);
  }
  if (m.vertices.size() != nv) {
    if (why) *why = path + ": file ends inside the vertex list";
    return false;
  }
  for (std::size_t i = 0; i < nf && std::getline(in, line); ++i) {
    std::istringstream ss(line);
    // A face of n vertices has n indices on its line: a count beyond what the line can hold
    // (2e9 allocated 8 GB) is refused before anything is allocated.
    int n = -1;
    ss >> n;
    if (n < 0 || static_cast<std::size_t>(n) > line.size() / 2) {
      if (why) *why = path + ": bad face line " + std::to_string(i);
      return false;
    }
    std::vector<int> poly(static_cast<std::size_t>(n));
    for (auto& p : poly) ss >> p;
    if (!ss) {
      if (why) *why = path + ": bad face line " + std::to_string(i);
      return false;
    }
    fan(m, poly);
  }
  return finish(m, nv, why, path);
}

}  // namespace

bool load_mesh_file(const std::string& path, TriangleMesh& out, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    if (why) *why = "cannot open mesh file '" + path + "'";
    return false;
  }
  out = TriangleMesh{};
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "obj" || ext == "OBJ") return load_obj(in, out, why, path);
  if (ext == "ply" || ext == "PLY") return load_ply(in, out, why, path);
  if (why) *why = "mesh file '" + path + "': unknown extension (use .obj or .ply)";
  return false;
}

}  // namespace peral::sim
