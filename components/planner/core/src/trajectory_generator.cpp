#include "peral/planner/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace peral::planner {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kPointsPerLap = 4000;
using Poly = std::vector<Point2>;

double wrap(double a) {
  return std::remainder(a, 2.0 * kPi);
}

/// One lap of a closed shape in the local frame (start at the origin heading +x), without the
/// closing point.
Poly closed_lap(const TrajectoryConfig& c) {
  Poly p;
  const int n = kPointsPerLap;
  for (int k = 0; k < n; ++k) {
    const double u = 2.0 * kPi * k / n;
    if (c.shape == "circle") {
      const double r = c.circle_radius;
      p.push_back({r * std::sin(u), r - r * std::cos(u)});
    } else if (c.shape == "oval") {
      const double a = 0.5 * c.oval_length, b = 0.5 * c.oval_width;
      p.push_back({a * std::sin(u), b - b * std::cos(u)});
    } else {  // figure8: left circle counter-clockwise, then right circle clockwise
      const double r = 0.5 * c.figure8_diameter;
      const double v = 2.0 * u;  // each circle gets half of the lap
      if (k < n / 2)
        p.push_back({r * std::sin(v), r - r * std::cos(v)});
      else
        p.push_back({r * std::sin(v), -r + r * std::cos(v)});
    }
  }
  return p;
}

/// Catmull-Rom through the file points: tangent-continuous, so yaw and curvature stay finite.
Poly smooth_polyline(const Poly& pts) {
  Poly out;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Point2& p0 = pts[i == 0 ? 0 : i - 1];
    const Point2& p1 = pts[i];
    const Point2& p2 = pts[i + 1];
    const Point2& p3 = pts[std::min(pts.size() - 1, i + 2)];
    const double len = std::hypot(p2.x - p1.x, p2.y - p1.y);
    const int n = std::max(2, static_cast<int>(std::ceil(len / 0.005)));
    for (int k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) / n, t2 = t * t, t3 = t2 * t;
      auto cr = [&](double a, double b, double c, double d) {
        return 0.5 * (2 * b + (-a + c) * t + (2 * a - 5 * b + 4 * c - d) * t2 +
                      (-a + 3 * b - 3 * c + d) * t3);
      };
      out.push_back({cr(p0.x, p1.x, p2.x, p3.x), cr(p0.y, p1.y, p2.y, p3.y)});
    }
  }
  out.push_back(pts.back());
  return out;
}

struct Profile {
  double V, Tr, T, L;
  /// Arc length and speed at time t (raised-cosine ramps).
  void at(double t, double& s, double& v) const {
    auto ramp_s = [this](double tau) {
      return 0.5 * V * (tau - Tr / kPi * std::sin(kPi * tau / Tr));
    };
    auto ramp_v = [this](double tau) { return 0.5 * V * (1.0 - std::cos(kPi * tau / Tr)); };
    t = std::clamp(t, 0.0, T);
    if (t < Tr) {
      s = ramp_s(t), v = ramp_v(t);
    } else if (t <= T - Tr) {
      s = 0.5 * V * Tr + V * (t - Tr), v = V;
    } else {
      s = L - ramp_s(T - t), v = ramp_v(T - t);
    }
  }
};

}  // namespace

bool TrajectoryGenerator::load_csv(const std::string& path, std::vector<Point2>& out,
                                   std::string* error) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = "cannot open path file '" + path + "'";
    return false;
  }
  out.clear();
  std::string line;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    double x, y;
    if (!(is >> x >> y) || !std::isfinite(x) || !std::isfinite(y)) {
      if (out.empty() && lineno == 1) continue;  // header line
      if (error)
        *error = path + ":" + std::to_string(lineno) + ": expected 'x,y', got '" + line + "'";
      return false;
    }
    if (!out.empty() && std::hypot(x - out.back().x, y - out.back().y) < 1e-6)
      continue;  // duplicate
    out.push_back({x, y});
  }
  if (out.size() < 2) {
    if (error)
      *error = path + ": needs at least 2 distinct points, got " + std::to_string(out.size());
    return false;
  }
  return true;
}

TrajectoryResult TrajectoryGenerator::generate(const TrajectoryConfig& c) {
  TrajectoryResult r;
  auto fail = [&r](const std::string& why) {
    r.error = why;
    return r;
  };
  // 1. Validate.
  if (c.shape != "figure8" && c.shape != "circle" && c.shape != "oval" && c.shape != "file")
    return fail("shape: '" + c.shape + "' is not one of figure8, circle, oval, file");
  if (!(c.speed > 0.0 && c.speed <= 2.0))
    return fail("speed: must be in (0, 2] m/s, got " + std::to_string(c.speed));
  if (!(c.accel > 0.0 && c.accel <= 10.0))
    return fail("accel: must be in (0, 10] m/s^2, got " + std::to_string(c.accel));
  if (c.laps < 1 || c.laps > 1000)
    return fail("laps: must be in [1, 1000], got " + std::to_string(c.laps));
  if (!(c.sample_dt > 0.0 && c.sample_dt <= 1.0)) return fail("sample_dt: must be in (0, 1] s");
  if (!(c.figure8_diameter > 0 && c.circle_radius > 0 && c.oval_length > 0 && c.oval_width > 0))
    return fail("shape sizes must be positive");
  if (!std::isfinite(c.origin_x) || !std::isfinite(c.origin_y) || !std::isfinite(c.heading))
    return fail("origin/heading must be finite");

  // 2. Dense polyline in the world frame.
  Poly poly;
  if (c.shape == "file") {
    Poly pts;
    if (!load_csv(c.file, pts, &r.error)) return r;
    poly = smooth_polyline(pts);
  } else {
    const Poly lap = closed_lap(c);
    const double ch = std::cos(c.heading), sh = std::sin(c.heading);
    for (int l = 0; l < c.laps; ++l)
      for (const auto& p : lap)
        poly.push_back({c.origin_x + ch * p.x - sh * p.y, c.origin_y + sh * p.x + ch * p.y});
    poly.push_back({c.origin_x, c.origin_y});
  }

  // 3. Arc length, tangent heading, curvature.
  const std::size_t n = poly.size();
  std::vector<double> s(n, 0.0), yaw(n, 0.0), kappa(n, 0.0);
  for (std::size_t k = 1; k < n; ++k)
    s[k] = s[k - 1] + std::hypot(poly[k].x - poly[k - 1].x, poly[k].y - poly[k - 1].y);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(n - 1, k + 1);
    yaw[k] = std::atan2(poly[b].y - poly[a].y, poly[b].x - poly[a].x);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(n - 1, k + 1);
    kappa[k] = s[b] > s[a] ? wrap(yaw[b] - yaw[a]) / (s[b] - s[a]) : 0.0;
  }
  r.length = s.back();

  // 4. Speed profile; short paths lower the cruise speed so both ramps fit.
  Profile pr;
  pr.L = r.length;
  pr.V = c.speed;
  pr.Tr = kPi * pr.V / (2.0 * c.accel);
  if (pr.V * pr.Tr > pr.L) {
    pr.V = std::sqrt(2.0 * c.accel * pr.L / kPi);
    pr.Tr = kPi * pr.V / (2.0 * c.accel);
  }
  pr.T = pr.L / pr.V + pr.Tr;
  r.duration = pr.T;

  // 5. Samples.
  const std::size_t m = static_cast<std::size_t>(std::ceil(pr.T / c.sample_dt));
  r.samples.reserve(m + 1);
  for (std::size_t k = 0; k <= m; ++k) {
    const double t = std::min(pr.T, static_cast<double>(k) * c.sample_dt);
    double sk, vk;
    pr.at(t, sk, vk);
    const auto it = std::lower_bound(s.begin(), s.end(), sk);
    const std::size_t j = std::clamp<std::size_t>(it - s.begin(), 1, n - 1);
    const double f =
        s[j] > s[j - 1] ? std::clamp((sk - s[j - 1]) / (s[j] - s[j - 1]), 0.0, 1.0) : 0.0;
    TrajSample q;
    q.t = t;
    q.x = poly[j - 1].x + f * (poly[j].x - poly[j - 1].x);
    q.y = poly[j - 1].y + f * (poly[j].y - poly[j - 1].y);
    q.yaw = wrap(yaw[j - 1] + f * wrap(yaw[j] - yaw[j - 1]));
    q.v = vk;
    q.w = vk * (kappa[j - 1] + f * (kappa[j] - kappa[j - 1]));
    if (!r.samples.empty() && !(t > r.samples.back().t)) break;
    r.samples.push_back(q);
  }
  r.ok = true;
  return r;
}

}  // namespace peral::planner
