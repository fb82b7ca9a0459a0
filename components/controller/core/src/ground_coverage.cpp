#include "peral/controller/ground_coverage.hpp"

#include <octomap/OcTree.h>

#include "peral/controller/near_ground_cells.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {
namespace {

// The share of the annulus's sample points (x + dx, y + dy) for which `covered` holds: the one
// sampling grid both figures use, so they stay equal.
template <class Covered>
double annulus_share(double x, double y, const GroundCoverageConfig& cfg, Covered covered) {
  const double step = std::max(cfg.cell, 1e-3);
  int total = 0, hits = 0;
  for (double dx = -cfg.radius; dx <= cfg.radius; dx += step)
    for (double dy = -cfg.radius; dy <= cfg.radius; dy += step) {
      const double r = std::hypot(dx, dy);
      if (r > cfg.radius || r < cfg.min_radius) continue;
      ++total;
      hits += covered(x + dx, y + dy);
    }
  return total > 0 ? static_cast<double>(hits) / total : 0.0;
}

}  // namespace

double GroundCoverage::compute(const octomap::OcTree& tree, double x, double y,
                               const GroundCoverageConfig& cfg) {
  if (tree.size() == 0 || !std::isfinite(x) || !std::isfinite(y)) return 0.0;
  const double res = tree.getResolution();
  return annulus_share(x, y, cfg, [&](double px, double py) {
    for (double z = cfg.z_low + 0.5 * res; z < cfg.z_high; z += res) {
      const octomap::OcTreeNode* n = tree.search(px, py, z);
      if (n && tree.isNodeOccupied(n)) return true;
    }
    return false;
  });
}

double GroundCoverage::compute(const NearGroundCells& cells, double x, double y,
                               const GroundCoverageConfig& cfg) {
  if (!std::isfinite(x) || !std::isfinite(y)) return 0.0;
  return annulus_share(x, y, cfg, [&](double px, double py) { return cells.covered(px, py); });
}

}  // namespace peral::controller
