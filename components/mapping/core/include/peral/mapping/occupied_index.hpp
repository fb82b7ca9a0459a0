#pragma once
// A set of map voxels (which are occupied; which are clamped) as 8x8x8-voxel blocks of 512-bit
// masks: the seen-through carving asks it for every voxel every ray crosses and the map update
// for every voxel it would update, so a lookup must cost a few ns, not an octree descent. The
// mapper keeps it in step with the map.
#include <octomap/OcTree.h>  // (OcTreeKey.h alone does not compile)

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace peral::mapping {

class OccupiedIndex {
 public:
  static constexpr int kShift = 3;  ///< block = 2^3 voxels per axis
  static constexpr std::uint32_t kNone = 0xffffffffu;
  using Mask = std::array<std::uint64_t, 8>;  ///< word = z & 7, bit = (y & 7) * 8 + (x & 7)

  void set(const octomap::OcTreeKey& k, bool occupied);
  /// Block index of block coordinates (key >> kShift per axis), or kNone when it has never held
  /// an occupied voxel.
  std::uint32_t find(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) const;
  const Mask& mask(std::uint32_t block) const { return masks_[block]; }
  static bool test(const Mask& m, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return (m[z & 7] >> ((y & 7) * 8 + (x & 7))) & 1u;
  }
  bool contains(const octomap::OcTreeKey& k) const {
    const auto b = find(k[0] >> kShift, k[1] >> kShift, k[2] >> kShift);
    return b != kNone && test(masks_[b], k[0], k[1], k[2]);
  }
  std::size_t blocks() const { return masks_.size(); }
  /// Occupied voxel keys with lo <= key <= hi on every axis, appended to `out` in Morton order
  /// (morton.hpp: the octree's depth-first leaf order). Cost ~ the blocks the box spans.
  void keys_in(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi,
               std::vector<octomap::OcTreeKey>& out) const;
  void clear();

 private:
  static std::uint64_t block_key(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) {
    return (std::uint64_t{bx} << 26) | (std::uint64_t{by} << 13) | bz;
  }
  struct Slot {
    std::uint64_t key{~std::uint64_t{0}};
    std::uint32_t block{kNone};
  };
  static constexpr std::size_t kCache =
      1u << 14;  ///< direct-mapped: rays from one origin revisit blocks
  static std::size_t slot_of(std::uint64_t key) {
    return (key * 0x9E3779B97F4A7C15ull) >> (64 - 14);
  }

  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::vector<Mask> masks_;
  mutable std::vector<Slot> cache_ = std::vector<Slot>(kCache);
};

}  // namespace peral::mapping
