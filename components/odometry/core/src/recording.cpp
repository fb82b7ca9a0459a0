#include "peral/odometry/recording.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace peral::odometry {
namespace {

constexpr char kMagic[8] = {'P', 'E', 'R', 'A', 'L', 'R', 'E', 'C'};
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), out_(path, std::ios::binary) {
    if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  }
  template <class T>
  void put(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void pose(const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.rotation());
    for (double v : {T.translation().x(), T.translation().y(), T.translation().z(), q.w(), q.x(),
                     q.y(), q.z()})
      put(v);
  }
  void vec(const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); }
  void finish() {
    out_.flush();
    if (!out_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error(path + ": cannot open");
  }
  template <class T>
  T get(const char* what) {
    T v;
    if (!in_.read(reinterpret_cast<char*>(&v), sizeof(T)))
      throw std::runtime_error(path_ + ": truncated at " + what);
    return v;
  }
  std::uint64_t count(const char* what, std::uint64_t max) {
    const auto n = get<std::uint64_t>(what);
    if (n > max)
      throw std::runtime_error(path_ + ": absurd " + what + " count " + std::to_string(n));
    return n;
  }
  std::string str(const char* what) {
    const auto n = get<std::uint32_t>(what);
    if (n > 4096) throw std::runtime_error(path_ + ": absurd string length at " + what);
    std::string s(n, '\0');
    if (!in_.read(s.data(), n)) throw std::runtime_error(path_ + ": truncated at " + what);
    return s;
  }
  Eigen::Isometry3d pose(const char* what) {
    double v[7];
    for (double& x : v) x = get<double>(what);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    T.linear() = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized().toRotationMatrix();
    return T;
  }
  Eigen::Vector3d vec(const char* what) {
    const double x = get<double>(what), y = get<double>(what), z = get<double>(what);
    return {x, y, z};
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
};

}  // namespace

void Recording::save(const std::string& path) const {
  Writer w(path);
  for (char c : kMagic) w.put(c);
  w.put(kVersion);
  w.str(name);
  w.pose(initial_lidar);
  w.put(static_cast<std::uint64_t>(imu.size()));
  for (const auto& s : imu) w.put(s.t), w.vec(s.gyro), w.vec(s.acc);
  w.put(static_cast<std::uint64_t>(truth.size()));
  for (const auto& s : truth) w.put(s.t), w.pose(s.lidar), w.vec(s.pivot);
  w.put(static_cast<std::uint64_t>(frames.size()));
  for (const auto& f : frames) {
    w.put(f.stamp);
    w.put(static_cast<std::uint32_t>(f.points.size()));
    for (const auto& p : f.points)
      w.put(p.p.x()), w.put(p.p.y()), w.put(p.p.z()), w.put(p.intensity), w.put(p.t);
  }
  w.finish();
}

Recording Recording::load(const std::string& path) {
  Reader r(path);
  char magic[8];
  for (char& c : magic) c = r.get<char>("magic");
  if (std::memcmp(magic, kMagic, 8) != 0)
    throw std::runtime_error(path + ": not a PERAL recording (bad magic)");
  const auto version = r.get<std::uint32_t>("version");
  if (version != kVersion)
    throw std::runtime_error(path + ": unsupported version " + std::to_string(version));
  Recording rec;
  rec.name = r.str("name");
  rec.initial_lidar = r.pose("initial pose");
  rec.imu.resize(r.count("imu", 100'000'000));
  for (auto& s : rec.imu) s.t = r.get<double>("imu"), s.gyro = r.vec("imu"), s.acc = r.vec("imu");
  rec.truth.resize(r.count("truth", 100'000'000));
  for (auto& s : rec.truth)
    s.t = r.get<double>("truth"), s.lidar = r.pose("truth"), s.pivot = r.vec("truth");
  rec.frames.resize(r.count("frames", 10'000'000));
  for (auto& f : rec.frames) {
    f.stamp = r.get<double>("frame");
    const auto n = r.get<std::uint32_t>("frame size");
    if (n > 10'000'000) throw std::runtime_error(path + ": absurd frame size " + std::to_string(n));
    f.points.resize(n);
    for (auto& p : f.points) {
      const float x = r.get<float>("point"), y = r.get<float>("point"), z = r.get<float>("point");
      p.p = {x, y, z};
      p.intensity = r.get<float>("point");
      p.t = r.get<float>("point");
    }
  }
  return rec;
}

TruthSample Recording::truth_at(double t) const {
  if (truth.empty()) return {};
  if (t <= truth.front().t) return truth.front();
  if (t >= truth.back().t) return truth.back();
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const TruthSample& s, double v) { return s.t < v; });
  const TruthSample& b = *it;
  const TruthSample& a = *(it - 1);
  const double u = (t - a.t) / std::max(1e-12, b.t - a.t);
  TruthSample s;
  s.t = t;
  s.lidar.translation() = (1 - u) * a.lidar.translation() + u * b.lidar.translation();
  s.lidar.linear() = Eigen::Quaterniond(a.lidar.rotation())
                         .slerp(u, Eigen::Quaterniond(b.lidar.rotation()))
                         .toRotationMatrix();
  s.pivot = (1 - u) * a.pivot + u * b.pivot;
  return s;
}

}  // namespace peral::odometry
