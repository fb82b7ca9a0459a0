#pragma once
// Synthetic worlds for mapping tests and benchmarks: oriented boxes, ray-cast scans from a
// LiDAR-like sensor (random directions in an elevation band, range noise), seeded.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace peral::mapping::testing {

struct Obb {
  Eigen::Vector3d centre;
  Eigen::Vector3d half;
  Eigen::Matrix3d R{Eigen::Matrix3d::Identity()};  ///< box axes in world
};

inline Eigen::Matrix3d rot_zy(double yaw, double pitch) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

class Scene {
 public:
  std::vector<Obb> boxes;

  void box(const Eigen::Vector3d& c, const Eigen::Vector3d& size,
           const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
    boxes.push_back({c, size / 2, R});
  }
  /// Floor (top at z = 0) and a closed room of walls (height h) around [-sx/2, sx/2] x [-sy/2,
  /// sy/2].
  void room(double sx, double sy, double h, bool walls = true) {
    box({0, 0, -0.05}, {sx + 1, sy + 1, 0.1});
    if (!walls) return;
    box({sx / 2 + 0.1, 0, h / 2}, {0.2, sy, h});
    box({-sx / 2 - 0.1, 0, h / 2}, {0.2, sy, h});
    box({0, sy / 2 + 0.1, h / 2}, {sx, 0.2, h});
    box({0, -sy / 2 - 0.1, h / 2}, {sx, 0.2, h});
  }
  /// Ramp rising along +x from (x0, *) with slope `deg`, length L along the slope, width W.
  /// Returns the top-surface height function's parameters via `surface()`.
  void ramp(double x0, double y0, double L, double W, double deg) {
    ramp_x0_ = x0;
    ramp_tan_ = std::tan(deg * M_PI / 180);
    const double th = deg * M_PI / 180, T = 0.2;
    const Eigen::Matrix3d R = rot_zy(0, -th);  // pitch so that +x rises
    const Eigen::Vector3d top_mid(x0 + L / 2 * std::cos(th), y0, L / 2 * std::sin(th));
    box(top_mid - R.col(2) * T / 2, {L, W, T}, R);
    ramp_R_ = R;
  }
  /// Point on the ramp top surface at x (world), y.
  Eigen::Vector3d ramp_surface(double x, double y) const {
    return {x, y, (x - ramp_x0_) * ramp_tan_};
  }
  const Eigen::Matrix3d& ramp_rotation() const { return ramp_R_; }

  /// A lying human-sized dummy (head, torso, legs) on a surface point `base` with surface
  /// rotation `S` (identity = flat floor), long axis along S * (cos yaw, sin yaw, 0).
  /// Returns the centroid of its bounding box.
  Eigen::Vector3d dummy(const Eigen::Vector3d& base, double yaw,
                        const Eigen::Matrix3d& S = Eigen::Matrix3d::Identity()) {
    const Eigen::Matrix3d R = S * rot_zy(yaw, 0);
    auto part = [&](double along, double len, double wid, double hgt) {
      box(base + R * Eigen::Vector3d(along, 0, hgt / 2), {len, wid, hgt}, R);
    };
    part(-0.45, 0.8, 0.32, 0.16);                       // legs      [-0.85, -0.05]
    part(0.3, 0.7, 0.45, 0.24);                         // torso     [-0.05, 0.65]
    part(0.75, 0.22, 0.18, 0.2);                        // head      [0.64, 0.86]
    return base + R * Eigen::Vector3d(0.005, 0, 0.12);  // bbox centre: length 1.71, height 0.24
  }
  /// Chair: 4 legs, seat at 0.45 m, back to 0.9 m.
  void chair(double x, double y) {
    for (double dx : {-0.2, 0.2})
      for (double dy : {-0.2, 0.2}) box({x + dx, y + dy, 0.225}, {0.03, 0.03, 0.45});
    box({x, y, 0.46}, {0.45, 0.45, 0.03});
    box({x - 0.215, y, 0.68}, {0.02, 0.45, 0.42});
  }

  /// A 12 x 8 x 3 m lab: walls, desks, cabinets, chairs, a lying dummy.
  void lab() {
    room(12, 8, 3);
    box({0, 0, 3.05}, {12.4, 8.4, 0.1});  // ceiling: every ray returns, ~20k points per frame
    for (double x : {-3.5, 0.0, 3.5}) {
      box({x, 3.2, 0.74}, {1.6, 0.8, 0.03});  // desk top
      for (double dx : {-0.75, 0.75})
        for (double dy : {-0.35, 0.35}) box({x + dx, 3.2 + dy, 0.37}, {0.05, 0.05, 0.74});
      chair(x, 2.3);
    }
    box({-5.6, -2.0, 1.0}, {0.6, 1.2, 2.0});  // cabinets
    box({5.6, -1.0, 1.0}, {0.6, 2.0, 2.0});
    dummy({1.5, -2.0, 0.0}, 0.7);
  }
  /// Nearest hit distance along unit `d` from `o`, or +inf.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& b : boxes) {
      const Eigen::Vector3d lo = b.R.transpose() * (o - b.centre), ld = b.R.transpose() * d;
      double t0 = 0, t1 = best;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(ld[a]) < 1e-12) {
          if (std::abs(lo[a]) > b.half[a]) hit = false;
          continue;
        }
        double ta = (-b.half[a] - lo[a]) / ld[a], tb = (b.half[a] - lo[a]) / ld[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) hit = false;
      }
      if (hit && t0 > 1e-6 && t0 < best) best = t0;
    }
    return best;
  }

  /// `n` rays from `o`, azimuth uniform, elevation uniform in [el_min, el_max] deg, Gaussian
  /// range noise `sigma`; returns world-frame hit points within max_range.
  std::vector<Eigen::Vector3f> scan(const Eigen::Vector3d& o, int n, std::mt19937& rng,
                                    double el_min = -40, double el_max = 52, double sigma = 0.01,
                                    double max_range = 20) const {
    std::uniform_real_distribution<double> az(0, 2 * M_PI),
        el(el_min * M_PI / 180, el_max * M_PI / 180);
    std::normal_distribution<double> noise(0, sigma);
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(n);
    for (int i = 0; i < n; ++i) {
      const double a = az(rng), e = el(rng);
      const Eigen::Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      const double t = cast(o, d);
      if (t < max_range)
        pts.push_back((o + d * (t + (sigma > 0 ? noise(rng) : 0.0))).cast<float>());
    }
    return pts;
  }

 private:
  double ramp_x0_{0}, ramp_tan_{0};
  Eigen::Matrix3d ramp_R_{Eigen::Matrix3d::Identity()};
};

}  // namespace peral::mapping::testing
