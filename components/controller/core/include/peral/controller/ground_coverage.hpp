#pragma once
// Near-ground coverage around the robot from the OctoMap: the share of floor cells in an annulus
// around the robot whose near-ground band holds an occupied voxel (floor or low obstacle seen).
// This is the perception need of adaptive excitation when no reference map gives completeness.
namespace octomap {
class OcTree;
}

namespace peral::controller {

class NearGroundCells;

struct GroundCoverageConfig {
  double radius{2.5};      ///< outer radius [m]
  double min_radius{0.3};  ///< inner radius (under the shell nothing is visible) [m]
  double cell{0.1};        ///< sampling grid [m]
  double z_low{-0.1};      ///< near-ground band, world z [m]
  double z_high{0.3};      ///< [m]
};

class GroundCoverage {
 public:
  /// Coverage in [0, 1]; 0 for an empty tree.
  static double compute(const octomap::OcTree& tree, double x, double y,
                        const GroundCoverageConfig& cfg = {});
  /// The same figure from the decoded band (NearGroundCells::from_binary with the same `cfg`):
  /// equal to compute(tree, ...) on the tree those bytes describe.
  static double compute(const NearGroundCells& cells, double x, double y,
                        const GroundCoverageConfig& cfg = {});
};

}  // namespace peral::controller
