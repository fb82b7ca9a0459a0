#pragma once
// Seen-through test for one ray: which occupied map voxels does the ray from `origin` to its
// endpoint cross with free space between them and the surface it hit? Walks 8^3-voxel blocks
// (Amanatides-Woo) and steps single voxels only inside blocks where the ray may cross occupied
// ones, so a ray through known free space costs a few block steps.
//
// Guarantee (what a "seen-through" voxel is): an occupied voxel V is reported when the ray
// crosses V, then at least one voxel that is not occupied, before reaching the voxel of its
// endpoint, and V lies more than `margin` short of the endpoint. The run of occupied voxels
// that reaches the endpoint voxel without a gap is never reported: that is the surface the ray
// hit or grazes (floors and walls at grazing incidence stay), whatever its length.
//
// The block skips are exact: a block is skipped only when no voxel the single-voxel walk would
// visit in it (those in the box of the ray's segment there, widened by 1e-6 voxel against
// rounding) is occupied, so the result is the one of stepping every voxel (`exhaustive`, tested).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "peral/mapping/occupied_index.hpp"

namespace peral::mapping {

class SeeThroughWalker {
 public:
  /// `exhaustive`: step every voxel of every block, no skips (the reference, for tests).
  SeeThroughWalker(const OccupiedIndex& index, double resolution, bool exhaustive = false)
      : index_(index), inv_res_(1.0 / resolution), exhaustive_(exhaustive) {}
  /// Append the packed keys (OcTreeKey x << 32 | y << 16 | z) of the seen-through voxels of the
  /// ray origin -> end (world coordinates) to `out`. `margin` [m] before `end` is never reported.
  /// Returns the number of single-voxel steps taken (cost).
  /// `from` [m]: no occupied voxel is entered closer than this to the origin
  /// (see_through_bound.hpp); the walk starts in the block the ray is in there, exactly as the
  /// walk from the origin would be when it got there (the result is the same), and a ray that
  /// cannot report anything (`from` past the margin) is not walked.
  std::size_t walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& end, float margin,
                   std::vector<std::uint64_t>& out, double from = 0.0);
  std::size_t blocks_visited() const { return blocks_; }  ///< 8^3 blocks entered (all walks)

 private:
  struct Cand {
    std::uint64_t key;
    double t;  ///< ray parameter [0, 1] where the voxel is left
  };
  struct Ray;
  void confirm();
  bool block_voxels(const Ray& r, double t, double t_in, double t_exit, const int c[3],
                    const OccupiedIndex::Mask& m, std::size_t& steps);
  static bool crosses_occupied(const Ray& r, double t0, double t1, const int c[3],
                               const OccupiedIndex::Mask& m);

  const OccupiedIndex& index_;
  double inv_res_;
  bool exhaustive_;
  double t_limit_{1.0};  ///< voxels left after this t are within the margin
  std::vector<Cand> run_;
  std::vector<std::uint64_t>* out_{nullptr};
  std::size_t blocks_{0};
};

}  // namespace peral::mapping
