#pragma once
// Where inside a map voxel the surface is: per voxel (the map's resolution and grid), the highest
// and the mean height of the LiDAR returns that fell into it. The occupancy map knows only that a
// voxel holds a surface, so a flat top whose height lies near a voxel boundary reads one voxel
// higher in some columns than in others (returns a few millimetres above the boundary): a
// 0.05 m "step" that a bench or a rolled carpet does not have. The ground-target detector takes
// its heights from here instead (DETECTOR.md, "Heights inside a voxel"). Fed with the same
// world-frame returns as the map (same range limits), kept only in a height band (the detector's
// box); a voxel the map sees free again is forgotten (its returns were of something that left).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "peral/mapping/voxel_change.hpp"

namespace peral::mapping {

struct ReturnHeightsConfig {
  double voxel{0.05};      ///< [m] the map's resolution (same grid: boundaries at k * voxel)
  double min_range{0.15};  ///< [m] closer returns are dropped (as the mapper's min_range)
  double max_range{12.0};  ///< [m] farther returns are no hits (as the mapper's max_range)
  double z_min{-1.0};      ///< [m] returns below are not kept
  double z_max{2.5};       ///< [m] returns above are not kept (the detector looks lower)
  std::size_t max_voxels{
      std::size_t{1}
      << 21};  ///< voxels kept at most (~96 MB: 24 B slots, table at most half full); then counted
};

class ReturnHeights {
 public:
  static constexpr float kNone = std::numeric_limits<float>::quiet_NaN();

  explicit ReturnHeights(const ReturnHeightsConfig& cfg = {});
  /// Add one frame of world-frame returns seen from `origin`.
  void add(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin);
  /// Highest return height [m] in the voxel containing `p`; kNone if it holds none.
  float highest(const Eigen::Vector3f& p) const;
  /// Mean return height [m] in the voxel containing `p`; kNone if it holds none.
  float mean(const Eigen::Vector3f& p) const;
  /// Forget the returns of a map voxel (an OctoMap key at the same resolution).
  void forget(const octomap::OcTreeKey& key);
  /// Forget every voxel that flipped from occupied to not occupied in `changes`.
  void forget_freed(std::span<const VoxelChange> changes);
  std::size_t voxels() const { return size_; }
  std::size_t dropped() const { return dropped_; }  ///< returns not kept: max_voxels reached
  const ReturnHeightsConfig& config() const { return cfg_; }

 private:
  struct Cell {
    float highest{-std::numeric_limits<float>::infinity()};
    float mean{0};
    std::uint32_t count{0};
  };
  // Open addressing with linear probing: one frame looks up ~20k returns, and a node-based map
  // made each lookup a cache miss (~2.4 ms per frame in a lab run against ~0.5 ms now).
  struct Slot {
    std::uint64_t key{kEmpty};
    Cell cell;
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  ///< keys use 63 bits
  bool key(const Eigen::Vector3f& p, std::uint64_t& k) const;
  const Cell* find(const Eigen::Vector3f& p) const;
  std::size_t home(std::uint64_t k) const { return (k * 0x9E3779B97F4A7C15ull) >> shift_; }
  static constexpr std::size_t kAbsent = ~std::size_t{0};
  std::size_t slot_of(std::uint64_t k) const;  ///< the key's slot, kAbsent if absent
  Cell* insert(std::uint64_t k);      ///< the key's cell, added if absent (table grows first)
  void erase(std::uint64_t k);        ///< backward-shift deletion: no tombstones
  void rehash(std::size_t capacity);  ///< capacity: a power of two

  ReturnHeightsConfig cfg_;
  double factor_{20.0};  ///< 1 / voxel, computed as OctoMap computes its keys
  std::vector<Slot> slots_;
  std::size_t size_{0};
  int shift_{64};
  std::size_t dropped_{0};
  std::vector<std::uint64_t> frame_keys_;  ///< add(): the frame's kept returns (buffers reused)
  std::vector<float> frame_z_;
};

}  // namespace peral::mapping
