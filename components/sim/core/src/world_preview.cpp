#include "peral/sim/world_preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "peral/sim/ray_caster.hpp"
#include "peral/util/png.hpp"

namespace peral::sim {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

class Canvas {
 public:
  Canvas(int w, int h, double x0, double y1, double px)
      : w_(w), h_(h), x0_(x0), y1_(y1), px_(px), rgb_(3 * w * h, 255) {}
  int w() const { return w_; }
  int h() const { return h_; }
  double wx(int c) const { return x0_ + (c + 0.5) * px_; }
  double wy(int r) const { return y1_ - (r + 0.5) * px_; }
  void set(int c, int r, Rgb v) {
    if (c < 0 || r < 0 || c >= w_ || r >= h_) return;
    std::copy(v.begin(), v.end(), rgb_.begin() + 3 * (r * w_ + c));
  }
  void dot(double x, double y, double radius_m, Rgb v) {
    const int cc = int((x - x0_) / px_), rr = int((y1_ - y) / px_),
              rad = std::max(2, int(radius_m / px_));
    for (int dr = -rad; dr <= rad; ++dr)
      for (int dc = -rad; dc <= rad; ++dc)
        if (dr * dr + dc * dc <= rad * rad) set(cc + dc, rr + dr, v);
  }
  void line(double xa, double ya, double xb, double yb, Rgb v, int thick = 1) {
    const double len = std::hypot(xb - xa, yb - ya);
    const int n = std::max(2, int(2 * len / px_));
    for (int i = 0; i <= n; ++i) {
      const double s = double(i) / n;
      const int cc = int((xa + s * (xb - xa) - x0_) / px_),
                rr = int((y1_ - (ya + s * (yb - ya))) / px_);
      for (int d = -thick; d <= thick; ++d) {
        set(cc + d, rr, v);
        set(cc, rr + d, v);
      }
    }
  }
  bool write(const std::string& path, std::string* why) const {
    return util::write_png_rgb(path, w_, h_, rgb_.data(), why);
  }

 private:
  int w_, h_;
  double x0_, y1_, px_;
  std::vector<std::uint8_t> rgb_;
};

/// Height colour map: floor light grey, low objects blue -> green -> yellow -> red at 2 m+.
Rgb height_colour(double z, SurfaceKind k) {
  if (k == SurfaceKind::Floor || z < 0.005) return {225, 225, 220};
  if (k == SurfaceKind::Dummy) return {200, 40, 200};
  const double s = std::clamp(z / 2.0, 0.0, 1.0);
  const double r = std::clamp(2.0 * s - 0.5, 0.0, 1.0),
               g = std::clamp(1.5 - std::abs(4.0 * s - 1.5), 0.0, 1.0),
               b = std::clamp(1.0 - 2.0 * s, 0.0, 1.0);
  return {std::uint8_t(40 + 200 * r), std::uint8_t(40 + 200 * g), std::uint8_t(60 + 190 * b)};
}

}  // namespace

bool write_world_preview(const World& world, const std::string& path, const PreviewConfig& cfg,
                         std::string* why) {
  const auto& fe = world.floor_extent;
  const double x0 = fe.min().x() - cfg.margin, x1 = fe.max().x() + cfg.margin;
  const double y0 = fe.min().y() - cfg.margin, y1 = fe.max().y() + cfg.margin;
  const double px = std::max(cfg.pixel, std::max(x1 - x0, y1 - y0) / cfg.max_pixels);
  Canvas cv(int(std::ceil((x1 - x0) / px)), int(std::ceil((y1 - y0) / px)), x0, y1, px);
  RayCaster caster(world.mesh, [](SurfaceKind k) { return k != SurfaceKind::Ceiling; });
  const float top = 50.f;
  std::vector<Ray> rays(static_cast<std::size_t>(cv.w()));
  std::vector<RayHit> hits(rays.size());
  for (int r = 0; r < cv.h(); ++r) {
    for (int c = 0; c < cv.w(); ++c)
      rays[c] = {{float(cv.wx(c)), float(cv.wy(r)), top}, {0, 0, -1}};
    caster.cast(rays, 0.f, 100.f, hits);
    for (int c = 0; c < cv.w(); ++c) {
      if (!hits[c].hit()) {
        cv.set(c, r, {255, 255, 255});
        continue;
      }
      Rgb col = height_colour(top - hits[c].range, hits[c].kind);
      const float shade = 0.6f + 0.4f * hits[c].cos_incidence;  // slopes darker: ramps stand out
      for (auto& ch : col) ch = std::uint8_t(ch * shade);
      cv.set(c, r, col);
    }
  }
  const Rgb orange{255, 140, 0}, magenta{255, 0, 255}, red{220, 20, 20}, green{0, 170, 0};
  for (const auto& rp : world.ramps) {  // outline + uphill arrow
    const double c = std::cos(rp.foot.yaw), s = std::sin(rp.foot.yaw), hw = 0.5 * rp.width;
    auto P = [&](double u, double v) {
      return Eigen::Vector2d(rp.foot.x + u * c - v * s, rp.foot.y + u * s + v * c);
    };
    const std::array<Eigen::Vector2d, 4> q{P(0, -hw), P(rp.length, -hw), P(rp.length, hw),
                                           P(0, hw)};
    for (int i = 0; i < 4; ++i)
      cv.line(q[i].x(), q[i].y(), q[(i + 1) % 4].x(), q[(i + 1) % 4].y(), orange);
    const auto a = P(0.15 * rp.length, 0), b = P(0.85 * rp.length, 0),
               l = P(0.7 * rp.length, 0.15 * rp.width), rr = P(0.7 * rp.length, -0.15 * rp.width);
    cv.line(a.x(), a.y(), b.x(), b.y(), orange, 2);
    cv.line(b.x(), b.y(), l.x(), l.y(), orange, 2);
    cv.line(b.x(), b.y(), rr.x(), rr.y(), orange, 2);
  }
  if (world.dummy) {
    const auto& d = *world.dummy;
    const double c = std::cos(d.pose.yaw), s = std::sin(d.pose.yaw);
    const double hx = 0.5 * d.extent.x() + 0.05, hy = 0.5 * d.extent.y() + 0.05;
    auto P = [&](double u, double v) {
      return Eigen::Vector2d(d.centroid.x() + u * c - v * s, d.centroid.y() + u * s + v * c);
    };
    const std::array<Eigen::Vector2d, 4> q{P(-hx, -hy), P(hx, -hy), P(hx, hy), P(-hx, hy)};
    for (int i = 0; i < 4; ++i)
      cv.line(q[i].x(), q[i].y(), q[(i + 1) % 4].x(), q[(i + 1) % 4].y(), magenta, 2);
  }
  for (const auto& st : world.stations) {
    cv.dot(st.x(), st.y(), 0.08, red);
    cv.line(st.x() - 0.2, st.y(), st.x() + 0.2, st.y(), red);
    cv.line(st.x(), st.y() - 0.2, st.x(), st.y() + 0.2, red);
  }
  const auto& sp = world.start;
  cv.dot(sp.x, sp.y, 0.125, green);
  cv.line(sp.x, sp.y, sp.x + 0.5 * std::cos(sp.yaw), sp.y + 0.5 * std::sin(sp.yaw), green, 2);
  return cv.write(path, why);
}

}  // namespace peral::sim
