#pragma once
// A set of map voxels (which are occupied; which are clamped) as 8x8x8-voxel blocks of 512-bit
// masks: the seen-through carving asks it for every block every ray crosses and the map update
// for every voxel it would update, so a lookup must cost a few ns, not an octree descent. Blocks
// are found through dense 16^3-block chunks (6.4 m at 0.05 m voxels, 16 KB), created where a
// block first holds a voxel: a lookup is an array index once its chunk is cached (rays and
// Morton-sorted updates stay in a few chunks), a hash lookup only when the chunk changes. The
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
  std::uint32_t find(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) const {
    const std::uint32_t base = chunk(chunk_key(bx, by, bz));
    return base == kNone ? kNone : cells_[base + cell_of(bx, by, bz)];
  }
  const Mask& mask(std::uint32_t block) const { return masks_[block]; }
  /// find() in two steps, for callers that visit many blocks of one chunk (a ray): the chunk's
  /// first cell (kNone: no block of it ever held a voxel), then the block within it.
  static std::uint32_t chunk_id(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) {
    return chunk_key(bx, by, bz);
  }
  std::uint32_t chunk_base(std::uint32_t id) const { return chunk(id); }
  std::uint32_t block_in(std::uint32_t base, std::uint32_t bx, std::uint32_t by,
                         std::uint32_t bz) const {
    return cells_[base + cell_of(bx, by, bz)];
  }
  static bool test(const Mask& m, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return (m[z & 7] >> ((y & 7) * 8 + (x & 7))) & 1u;
  }
  /// Does the mask hold a voxel with lo <= (x, y, z) & 7 <= hi on every axis (block-local)?
  static bool any_in(const Mask& m, const int lo[3], const int hi[3]) {
    std::uint64_t w = 0;
    for (int z = lo[2]; z <= hi[2]; ++z) w |= m[static_cast<std::size_t>(z)];
    const std::uint64_t cols =
        ((0xffull >> (7 - (hi[0] - lo[0]))) << lo[0]) * 0x0101010101010101ull;
    const std::uint64_t rows = (~0ull >> (8 * (7 - (hi[1] - lo[1])))) << (8 * lo[1]);
    return (w & cols & rows) != 0;
  }
  bool contains(const octomap::OcTreeKey& k) const {
    const auto b = find(k[0] >> kShift, k[1] >> kShift, k[2] >> kShift);
    return b != kNone && test(masks_[b], k[0], k[1], k[2]);
  }
  /// Start loading the mask that holds k (a lookup of it soon will not wait for memory).
  void prefetch(const octomap::OcTreeKey& k) const {
    const auto b = find(k[0] >> kShift, k[1] >> kShift, k[2] >> kShift);
    if (b != kNone) __builtin_prefetch(&masks_[b]);
  }
  std::size_t blocks() const { return masks_.size(); }
  /// Occupied voxel keys with lo <= key <= hi on every axis, appended to `out` in Morton order
  /// (morton.hpp: the octree's depth-first leaf order). Cost ~ the blocks the box spans.
  void keys_in(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi,
               std::vector<octomap::OcTreeKey>& out) const;
  /// f(key) for every voxel in the set, in no particular order.
  template <class F>
  void for_each(F&& f) const {
    for_each_block([&](std::uint32_t bx, std::uint32_t by, std::uint32_t bz, const Mask& m) {
      const std::uint32_t x0 = bx << kShift, y0 = by << kShift, z0 = bz << kShift;
      for (std::uint32_t z = 0; z < 8; ++z)
        for (std::uint64_t w = m[z]; w; w &= w - 1) {
          const auto bit = static_cast<std::uint32_t>(__builtin_ctzll(w));
          f(octomap::OcTreeKey(static_cast<octomap::key_type>(x0 + (bit & 7u)),
                               static_cast<octomap::key_type>(y0 + (bit >> 3)),
                               static_cast<octomap::key_type>(z0 + z)));
        }
    });
  }
  /// f(bx, by, bz, mask) for every block that ever held a voxel (its mask may be empty now).
  template <class F>
  void for_each_block(F&& f) const {
    for (const auto& [ck, base] : chunks_) {
      const std::uint32_t cx = (ck >> 18) << kChunkShift, cy = ((ck >> 9) & 511u) << kChunkShift,
                          cz = (ck & 511u) << kChunkShift;
      for (std::uint32_t cell = 0; cell < kChunkCells; ++cell) {
        const std::uint32_t b = cells_[base + cell];
        if (b == kNone) continue;
        f(cx + (cell & kChunkMask), cy + ((cell >> kChunkShift) & kChunkMask),
          cz + (cell >> (2 * kChunkShift)), masks_[b]);
      }
    }
  }
  void clear();

 private:
  static constexpr int kChunkShift = 4;  ///< chunk = 2^4 blocks per axis
  static constexpr std::uint32_t kChunkMask = (1u << kChunkShift) - 1;
  static constexpr std::uint32_t kChunkCells = 1u << (3 * kChunkShift);
  static std::uint32_t chunk_key(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) {
    return ((bx >> kChunkShift) << 18) | ((by >> kChunkShift) << 9) | (bz >> kChunkShift);
  }
  static std::uint32_t cell_of(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) {
    return ((bz & kChunkMask) << (2 * kChunkShift)) | ((by & kChunkMask) << kChunkShift) |
           (bx & kChunkMask);
  }
  /// First cell of the chunk, or kNone when no block of it ever held a voxel.
  std::uint32_t chunk(std::uint32_t key) const {
    auto& s = cache_[(key * 2654435761u) >> (32 - kCacheBits)];
    if (s.key != key) {
      const auto it = chunks_.find(key);
      s = {key, it == chunks_.end() ? kNone : it->second};
    }
    return s.base;
  }
  struct Slot {
    std::uint32_t key{~0u};
    std::uint32_t base{kNone};
  };
  static constexpr int kCacheBits = 6;  ///< direct-mapped chunk cache (rays from one origin)

  std::unordered_map<std::uint32_t, std::uint32_t> chunks_;  ///< chunk key -> first cell
  std::vector<std::uint32_t> cells_;  ///< per block of a chunk: mask index, or kNone
  std::vector<Mask> masks_;
  mutable std::array<Slot, std::size_t{1} << kCacheBits> cache_{};
};

}  // namespace peral::mapping
