#pragma once
// Top-down view of an OctoMap for the browser: per x/y cell the height of the highest occupied
// voxel, quantised to one byte (0 = nothing seen), base64 for JSON.
#include <cstdint>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace peral::station {

struct TopDownGrid {
  double resolution{0};             ///< [m] cell size (the octree's leaf size)
  double x0{0}, y0{0};              ///< [m] world position of cell (0, 0)'s corner
  int width{0}, height{0};          ///< cells
  double z_min{0}, z_max{0};        ///< [m] heights that map to 1 and 255
  std::vector<std::uint8_t> cells;  ///< row-major, y rows; 0 = no occupied voxel
  std::size_t occupied{0};          ///< occupied leaves counted
};

struct TopDownOptions {
  int max_cells{250000};  ///< larger maps are drawn at a coarser multiple of the resolution
  double z_floor{-0.5};   ///< [m] voxels below are ignored (noise under the floor)
  double z_ceiling{3.0};  ///< [m] voxels above are ignored (ceiling)
};

TopDownGrid top_down(const octomap::OcTree& tree, const TopDownOptions& opt = {});
/// From OcTree::writeBinaryData bytes (the map/octomap payload); empty grid when they don't parse.
TopDownGrid top_down_from_binary(const std::uint8_t* data, std::size_t size, double resolution,
                                 const TopDownOptions& opt = {});
std::string base64(const std::vector<std::uint8_t>& bytes);

}  // namespace peral::station
