#include "peral/experiment/region.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <utility>

namespace peral::experiment {

Region::Region(RegionSpec spec, const std::vector<Eigen::Vector2d>& path, std::vector<double> floor)
    : spec_(std::move(spec)), floor_(std::move(floor)) {
  // Laps retrace the same curve: keep one sample per 5 cm cell.
  std::set<std::pair<long, long>> cells;
  for (const auto& p : path)
    if (p.allFinite() &&
        cells.insert({std::lround(p.x() / 0.05), std::lround(p.y() / 0.05)}).second)
      path_.push_back(p);
}

double Region::path_distance(double x, double y) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : path_)
    best = std::min(best, (p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y));
  return std::sqrt(best);
}

bool Region::contains(double x, double y) const {
  if (spec_.kind == "path") return path_distance(x, y) <= spec_.radius;
  if (spec_.kind == "room")
    return floor_.size() == 4 && x >= floor_[0] && x <= floor_[1] && y >= floor_[2] &&
           y <= floor_[3];
  if (spec_.kind == "polygon") {  // even-odd rule
    bool in = false;
    const auto& v = spec_.polygon;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
      if ((v[i][1] > y) != (v[j][1] > y) &&
          x < (v[j][0] - v[i][0]) * (y - v[i][1]) / (v[j][1] - v[i][1]) + v[i][0])
        in = !in;
    return in;
  }
  return true;
}

}  // namespace peral::experiment
