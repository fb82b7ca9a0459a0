#pragma once
// A bounded preview of a point cloud for a remote station: one point per occupied voxel (the
// centroid), then, if still too many, an even subsample, so the result never exceeds max_points.
#include <cstddef>
#include <vector>

namespace peral::station {

struct PreviewPoint {
  float x, y, z, intensity;
};

struct VoxelPreviewResult {
  std::vector<PreviewPoint> points;
  std::size_t voxels{0};  ///< occupied voxels before the cap
  std::size_t input{0};   ///< finite input points
};

VoxelPreviewResult voxel_preview(const std::vector<PreviewPoint>& in, double voxel,
                                 std::size_t max_points);

}  // namespace peral::station
