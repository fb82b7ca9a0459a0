#include "peral/controller/ground_coverage.hpp"

#include <octomap/OcTree.h>

#include "peral/controller/near_ground_cells.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

double GroundCoverage::compute(const octomap::OcTree& tree, double x, double y,
                               const GroundCoverageConfig& cfg) {
  if (tree.size() == 0 || !std::isfinite(x) || !std::isfinite(y)) return 0.0;
  const double res = tree.getResolution();
  const double step = std::max(cfg.cell, 1e-3);
  int total = 0, covered = 0;
  for (double dx = -cfg.radius; dx <= cfg.radius; dx += step)
    for (double dy = -cfg.radius; dy <= cfg.radius; dy += step) {
      const double r = std::hypot(dx, dy);
      if (r > cfg.radius || r < cfg.min_radius) continue;
      ++total;
      for (double z = cfg.z_low + 0.5 * res; z < cfg.z_high; z += res) {
        const octomap::OcTreeNode* n = tree.search(x + dx, y + dy, z);
        if (n && tree.isNodeOccupied(n)) {
          ++covered;
          break;
        }
      }
    }
  return total > 0 ? static_cast<double>(covered) / total : 0.0;
}

double GroundCoverage::compute(const NearGroundCells& cells, double x, double y,
                               const GroundCoverageConfig& cfg) {
  if (!std::isfinite(x) || !std::isfinite(y)) return 0.0;
  const double step = std::max(cfg.cell, 1e-3);
  int total = 0, covered = 0;
  for (double dx = -cfg.radius; dx <= cfg.radius; dx += step)
    for (double dy = -cfg.radius; dy <= cfg.radius; dy += step) {
      const double r = std::hypot(dx, dy);
      if (r > cfg.radius || r < cfg.min_radius) continue;
      ++total;
      covered += cells.covered(x + dx, y + dy);
    }
  return total > 0 ? static_cast<double>(covered) / total : 0.0;
}

}  // namespace peral::controller
