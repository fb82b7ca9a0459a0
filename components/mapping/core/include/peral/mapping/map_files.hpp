#pragma once
// Map and reference files: PCD (peral::util) and OctoMap .bt/.ot (checked before OctoMap reads
// them). Every failure returns a message naming the file and what is wrong; nothing throws.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "peral/mapping/voxel_set.hpp"
#include "peral/util/pcd.hpp"

namespace peral::mapping {

/// PCD files: peral::util's one hardened reader / writer (ascii, binary, binary_compressed).
using PcdReadResult = util::PcdCloud;
using util::read_pcd;
using util::write_pcd;

/// Load an OctoMap .bt (binary) or .ot file. nullptr with `why` on failure.
std::unique_ptr<octomap::OcTree> read_octree(const std::string& path, std::string* why);
/// Atomic .bt write (temp + rename).
bool write_octree(const octomap::OcTree& tree, const std::string& path, std::string* why = nullptr);

enum class MapFileKind { Missing, Empty, Octree, Pcd, Unknown };
/// Classify by content (magic line) first, extension second.
MapFileKind classify_map_file(const std::string& path);

struct VoxelSetLoad {
  bool ok{false};
  std::string error;
  VoxelSet voxels;
  double native_resolution{0.0};  ///< [m] of an octree file; 0 for point files
  std::size_t points{0};          ///< points read (PCD)
  std::size_t non_finite{0};      ///< points skipped (PCD)
};

/// Occupied voxels of a map file at `resolution` [m]. `resolution` <= 0 means "the file's own"
/// (an error for PCD, which has none). Coarser re-keying is allowed; finer than an octree's is
/// refused.
VoxelSetLoad load_voxel_set(const std::string& path, double resolution);

}  // namespace peral::mapping
