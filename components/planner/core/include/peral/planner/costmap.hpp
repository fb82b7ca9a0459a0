#pragma once
// 2D traversability grid: each cell Unknown / Free / Lethal, plus the distance to the nearest
// lethal cell (chamfer transform) that turns into "blocked" (closer than the robot radius) and a
// soft cost decaying away from obstacles, so paths keep clearance.
#include <cstdint>
#include <vector>

#include "peral/planner/types.hpp"

namespace peral::planner {

class Costmap {
 public:
  enum class Cell : std::uint8_t { Unknown = 0, Free = 1, Lethal = 2 };

  Costmap() = default;
  Costmap(double origin_x, double origin_y, int width, int height, double resolution);

  int width() const { return w_; }
  int height() const { return h_; }
  double resolution() const { return res_; }
  double origin_x() const { return ox_; }
  double origin_y() const { return oy_; }
  bool empty() const { return w_ == 0 || h_ == 0; }

  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < w_ && j < h_; }
  /// Cell containing (x, y); false if outside the grid.
  bool to_index(double x, double y, int& i, int& j) const;
  Point2 center(int i, int j) const;

  Cell cell(int i, int j) const { return cells_[idx(i, j)]; }
  void set(int i, int j, Cell c) { cells_[idx(i, j)] = c; }

  /// Distance field and costs. Call after all cells are set.
  /// cost = unknown_cost for Unknown cells + cost_scale * (1 - (d - r) / cost_radius) inside the
  /// band.
  void inflate(double robot_radius, double cost_radius, double cost_scale, double unknown_cost,
               bool unknown_is_obstacle);
  double distance(int i, int j) const { return dist_[idx(i, j)]; }  ///< to nearest lethal cell [m]
  double cost(int i, int j) const { return cost_[idx(i, j)]; }      ///< extra cost per metre [-]
  bool lethal(int i, int j) const { return cells_[idx(i, j)] == Cell::Lethal || hard_[idx(i, j)]; }
  /// Lethal or closer than the robot radius to a lethal cell.
  bool blocked(int i, int j) const { return lethal(i, j) || dist_[idx(i, j)] < radius_; }
  double robot_radius() const { return radius_; }

 private:
  std::size_t idx(int i, int j) const { return static_cast<std::size_t>(j) * w_ + i; }
  double ox_{0.0}, oy_{0.0}, res_{0.05};
  int w_{0}, h_{0};
  double radius_{0.0};
  std::vector<Cell> cells_;
  std::vector<std::uint8_t> hard_;  ///< unknown-as-obstacle marks
  std::vector<float> dist_, cost_;
};

}  // namespace peral::planner
