#include "peral/planner/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::planner {

Costmap::Costmap(double origin_x, double origin_y, int width, int height, double resolution)
    : ox_(origin_x),
      oy_(origin_y),
      res_(resolution),
      w_(std::max(0, width)),
      h_(std::max(0, height)) {
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  cells_.assign(n, Cell::Unknown);
  hard_.assign(n, 0);
  dist_.assign(n, std::numeric_limits<float>::infinity());
  cost_.assign(n, 0.0f);
}

bool Costmap::to_index(double x, double y, int& i, int& j) const {
  if (!std::isfinite(x) || !std::isfinite(y) || empty()) return false;
  const double fi = std::floor((x - ox_) / res_), fj = std::floor((y - oy_) / res_);
  if (fi < 0 || fj < 0 || fi >= w_ || fj >= h_) return false;
  i = static_cast<int>(fi);
  j = static_cast<int>(fj);
  return true;
}

Point2 Costmap::center(int i, int j) const {
  return {ox_ + (i + 0.5) * res_, oy_ + (j + 0.5) * res_};
}

void Costmap::inflate(double robot_radius, double cost_radius, double cost_scale,
                      double unknown_cost, bool unknown_is_obstacle) {
  radius_ = robot_radius;
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    hard_[k] = unknown_is_obstacle && cells_[k] == Cell::Unknown;
    dist_[k] = (cells_[k] == Cell::Lethal || hard_[k]) ? 0.0f : inf;
  }
  // Two-pass chamfer distance transform (1, sqrt 2) in cells.
  const float d1 = 1.0f, d2 = std::sqrt(2.0f);
  auto relax = [&](int i, int j, int di, int dj, float c) {
    const int a = i + di, b = j + dj;
    if (inside(a, b)) dist_[idx(i, j)] = std::min(dist_[idx(i, j)], dist_[idx(a, b)] + c);
  };
  for (int j = 0; j < h_; ++j)
    for (int i = 0; i < w_; ++i) {
      relax(i, j, -1, 0, d1), relax(i, j, 0, -1, d1), relax(i, j, -1, -1, d2),
          relax(i, j, 1, -1, d2);
    }
  for (int j = h_ - 1; j >= 0; --j)
    for (int i = w_ - 1; i >= 0; --i) {
      relax(i, j, 1, 0, d1), relax(i, j, 0, 1, d1), relax(i, j, 1, 1, d2), relax(i, j, -1, 1, d2);
    }
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    dist_[k] *= static_cast<float>(res_);
    double c = cells_[k] == Cell::Unknown ? unknown_cost : 0.0;
    const double beyond = dist_[k] - robot_radius;
    if (beyond >= 0.0 && beyond < cost_radius && cost_radius > 0.0) {
      const double f = 1.0 - beyond / cost_radius;
      c += cost_scale * f * f;
    }
    cost_[k] = static_cast<float>(c);
  }
}

}  // namespace peral::planner
