#pragma once
// OctoMap -> Costmap. Per cell: ground = lowest occupied voxel up to max_ground_z; the cell is
// lethal when an occupied voxel lies in (ground + step_height, ground + robot_height] (obstacle
// in the robot's height band), or when the ground plane fitted over a (2k+1)^2 window is steeper
// than max_slope (slopes above the climbable limit). Cells with only free voxels near the floor
// are Free, cells never observed are Unknown.
#include <memory>
#include <string>
#include <vector>

#include "peral/planner/costmap.hpp"

namespace octomap {
class OcTree;
}

namespace peral::planner {

struct CostmapConfig {
  double resolution{0.0};        ///< grid cell [m]; 0 = the OctoMap resolution
  double robot_radius{0.18};     ///< shell radius 0.125 + margin (pure pursuit cuts corners) [m]
  double robot_height{0.40};     ///< height band that collides [m]
  double step_height{0.08};      ///< higher steps are obstacles [m]
  double max_slope_deg{16.0};    ///< steeper ground is an obstacle [deg]
  int slope_window{3};           ///< half width k of the plane-fit window [cells]
  double max_ground_z{0.6};      ///< occupied voxels above this never count as ground [m]
  double inflation_radius{0.3};  ///< soft cost band beyond the robot radius [m]
  double cost_scale{3.0};        ///< soft cost at the robot radius [-]
  double unknown_cost{0.5};      ///< extra cost of unobserved cells [-]
  bool unknown_is_obstacle{false};
  double padding{0.5};  ///< grid margin around the map bounds [m]
  double floor_z{0.0};  ///< floor height used where no ground was seen [m]
  /// Bounds on what a map may cost (the tree comes from outside: a valid OctoMap can span 2^16
  /// voxels per axis, i.e. 4e9 cells, or hold one pruned leaf of 2^45 voxels).
  double max_cells{4e6};         ///< grid cells: 100 m x 100 m at 5 cm, ~60 MB [cells]
  double max_voxel_visits{5e7};  ///< tree-resolution voxels of the leafs expanded [voxels]
};

struct CostmapStats {
  int lethal{0}, slope{0}, free{0}, unknown{0};
  std::string rejected;  ///< non-empty: the map was refused (an empty costmap is returned), and why
};

class CostmapBuilder {
 public:
  static Costmap build(const octomap::OcTree& tree, const CostmapConfig& cfg,
                       CostmapStats* stats = nullptr);
  /// Parse peral::msg::Octomap data (OcTree::writeBinaryData stream, or a full .bt stream with
  /// header). nullptr + `error` on failure. Callers include <octomap/OcTree.h>.
  static std::unique_ptr<octomap::OcTree> parse(const std::vector<unsigned char>& data,
                                                double resolution, std::string* error);
};

}  // namespace peral::planner
