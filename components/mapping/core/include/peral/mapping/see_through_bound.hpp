#pragma once
// Where along a ray can the first occupied voxel be? A conservative per-direction lower bound,
// so that the seen-through walk (see_through_walker.hpp) starts where the map can first be hit
// and skips the rays that cannot see anything through: most rays cross known free space up to
// their own surface.
//
// A cube map of directions around a reference point R (world-fixed axes: the robot turning does
// not change it), each bin holding a lower bound on |X - R| over the occupied points X that a
// ray from anywhere within the slack box around R (`slack` in x and y, `slack_z` in z), in a
// direction of that bin, can reach. Built from the occupied voxels' boxes (one box per 8^3
// block: the box of its occupied voxels), each grown by the slack box and projected onto the faces
// it touches (exact: a box's extreme face coordinates are at its corners; a box crossing a face's
// plane spans that face to its edges); voxels that become occupied later are added one by one;
// voxels that become free leave the bins low (still a lower bound). Rebuilt around the sensor when
// it has left the slack box.
//
// Guarantee: for a ray from O (in the slack box) along the unit direction u, every occupied
// voxel that was added (or present at the last rebuild) and that the ray enters, it enters at a
// distance >= lower_bound(O, u) from O. With X = O + s u and |X - R| >= D (the bin's bound):
// s >= sqrt(D^2 - q^2) - p, p = u . (O - R), q^2 = |O - R|^2 - p^2 (exact, not |O - R| off).
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "peral/mapping/occupied_index.hpp"

namespace peral::mapping {

class SeeThroughBound {
 public:
  struct Config {
    double resolution{0.05};  ///< [m] voxel size of the index
    double slack{0.1};        ///< [m] the sensor may move this far from R in x and y ...
    double slack_z{0.04};     ///< [m] ... and this far in z before a rebuild (the floor is near)
    double range{12.0};       ///< [m] rays are at most this long: farther blocks are left out
    int bins{128};            ///< per cube face edge (0.9 deg at a face's centre)
    /// Voxels are splatted as boxes of up to this many per axis (the box of a block's occupied
    /// voxels in each 4^3 part). Measured on the tactical drive (BM_TrajectoryRun/2/60): 8 / 4 /
    /// 2 -> rebuilds of 0.6 / 2.2 / 7.1 ms, slack 0.06-0.25 m and 64-128 bins all within 7.5-8.5
    /// ms per frame; 4, 0.1 m, 128 the best.
    int box_voxels{4};
  };
  explicit SeeThroughBound(const Config& cfg);

  /// Can rays from `origin` [m] be bounded without a rebuild?
  bool covers(const Eigen::Vector3d& origin) const {
    const Eigen::Vector3d w = (origin - ref_).cwiseAbs();
    return built_ && w.x() <= cfg_.slack && w.y() <= cfg_.slack && w.z() <= cfg_.slack_z;
  }
  /// Around `origin` [m], from every occupied voxel of `index`.
  void rebuild(const OccupiedIndex& index, const Eigen::Vector3d& origin);
  /// A voxel that became occupied since (its key).
  void add(const octomap::OcTreeKey& k);
  /// Lower bound [m] on the distance from `origin` (covers() holds) along the unit direction
  /// `u` at which the ray first enters an occupied voxel (0 when it may be anywhere).
  double lower_bound(const Eigen::Vector3d& origin, const Eigen::Vector3d& u) const;
  std::size_t rebuilds() const { return rebuilds_; }

 private:
  /// Splat the box [lo, hi] (world [m]) at its distance from ref_.
  void splat(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  int bin(double c) const {  // face coordinate [-1, 1] -> bin (clamped first: c may be inf)
    const int b = static_cast<int>((std::clamp(c, -1.0, 1.0) + 1.0) * 0.5 * cfg_.bins);
    return b < cfg_.bins ? b : cfg_.bins - 1;
  }

  Config cfg_;
  Eigen::Vector3d ref_{0, 0, 0};
  bool built_{false};
  std::vector<float> depth_;  ///< [face][v][u]: lower bound on |X - R| [m]
  std::size_t rebuilds_{0};
};

}  // namespace peral::mapping
