#pragma once
// A VoxelQuery over a mapper's octree, as the mapping component answers it (tests, benchmarks).
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/voxel_query.hpp"

namespace peral::mapping::testing {

inline VoxelQuery query_of(const OccupancyMapper& m) {
  return [&m](const Eigen::Vector3f& p) {
    const auto* n = m.tree().search(double(p.x()), double(p.y()), double(p.z()));
    return !n                           ? VoxelState::Unknown
           : m.tree().isNodeOccupied(n) ? VoxelState::Occupied
                                        : VoxelState::Free;
  };
}

}  // namespace peral::mapping::testing
