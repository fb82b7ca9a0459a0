#include "peral/mapping/occupied_index.hpp"

#include <algorithm>
#include <utility>

#include "peral/mapping/morton.hpp"

namespace peral::mapping {

void OccupiedIndex::set(const octomap::OcTreeKey& k, bool occupied) {
  const std::uint32_t bx = k[0] >> kShift, by = k[1] >> kShift, bz = k[2] >> kShift;
  std::uint32_t b = find(bx, by, bz);
  if (b == kNone) {
    if (!occupied) return;
    const std::uint32_t key = chunk_key(bx, by, bz);
    std::uint32_t base = chunk(key);
    if (base == kNone) {
      base = static_cast<std::uint32_t>(cells_.size());
      cells_.resize(cells_.size() + kChunkCells, kNone);
      chunks_.emplace(key, base);
      cache_[(key * 2654435761u) >> (32 - kCacheBits)] = {key, base};  // never a stale "none"
    }
    b = static_cast<std::uint32_t>(masks_.size());
    masks_.push_back(Mask{});
    cells_[base + cell_of(bx, by, bz)] = b;
  }
  const std::uint64_t bit = std::uint64_t{1} << ((k[1] & 7) * 8 + (k[0] & 7));
  if (occupied)
    masks_[b][k[2] & 7] |= bit;
  else
    masks_[b][k[2] & 7] &= ~bit;
}

void OccupiedIndex::keys_in(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi,
                            std::vector<octomap::OcTreeKey>& out) const {
  // Local Morton order of the 512 voxels of a block: position l -> (x, y, z) in the block.
  static const auto local = [] {
    std::array<std::array<std::uint8_t, 3>, 512> t{};
    for (std::uint32_t l = 0; l < 512; ++l) {
      const auto k = morton::decode(l);
      t[l] = {static_cast<std::uint8_t>(k[0]), static_cast<std::uint8_t>(k[1]),
              static_cast<std::uint8_t>(k[2])};
    }
    return t;
  }();
  // Mask bit (z * 64 + y * 8 + x) -> local Morton position.
  static const auto morton_of = [] {
    std::array<std::uint16_t, 512> t{};
    for (std::uint32_t z = 0; z < 8; ++z)
      for (std::uint32_t y = 0; y < 8; ++y)
        for (std::uint32_t x = 0; x < 8; ++x)
          t[z * 64 + y * 8 + x] = static_cast<std::uint16_t>(morton::encode(x, y, z));
    return t;
  }();
  if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return;
  // 1. Blocks the box spans that hold an occupied voxel, in Morton order of block coordinates
  //    (= Morton order of their voxels' codes >> 9).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> blocks;
  for (std::uint32_t bz = lo[2] >> kShift; bz <= std::uint32_t(hi[2] >> kShift); ++bz)
    for (std::uint32_t by = lo[1] >> kShift; by <= std::uint32_t(hi[1] >> kShift); ++by)
      for (std::uint32_t bx = lo[0] >> kShift; bx <= std::uint32_t(hi[0] >> kShift); ++bx) {
        const auto b = find(bx, by, bz);
        if (b == kNone) continue;
        const auto& m = masks_[b];
        if (std::all_of(m.begin(), m.end(), [](std::uint64_t w) { return w == 0; })) continue;
        blocks.emplace_back(morton::encode(bx, by, bz), b);
      }
  std::sort(blocks.begin(), blocks.end());
  // 2. Their occupied voxels inside the box, in local Morton order: the set bits are moved to
  //    a Morton-ordered mask first, so the cost follows the voxels, not the 512 positions.
  for (const auto& [code, b] : blocks) {
    const auto base = morton::decode(code);
    const std::uint32_t x0 = std::uint32_t(base[0]) << kShift,
                        y0 = std::uint32_t(base[1]) << kShift,
                        z0 = std::uint32_t(base[2]) << kShift;
    const bool inside = x0 >= lo[0] && x0 + 7 <= hi[0] && y0 >= lo[1] && y0 + 7 <= hi[1] &&
                        z0 >= lo[2] && z0 + 7 <= hi[2];
    const auto& m = masks_[b];
    std::uint64_t ordered[8] = {};
    for (std::uint32_t z = 0; z < 8; ++z)
      for (std::uint64_t w = m[z]; w; w &= w - 1) {
        const std::uint32_t l = morton_of[z * 64 + static_cast<std::uint32_t>(__builtin_ctzll(w))];
        ordered[l >> 6] |= std::uint64_t{1} << (l & 63);
      }
    for (std::uint32_t i = 0; i < 8; ++i)
      for (std::uint64_t w = ordered[i]; w; w &= w - 1) {
        const auto& [x, y, z] = local[i * 64 + static_cast<std::uint32_t>(__builtin_ctzll(w))];
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(x0 + x),
                                   static_cast<octomap::key_type>(y0 + y),
                                   static_cast<octomap::key_type>(z0 + z));
        if (inside || (k[0] >= lo[0] && k[0] <= hi[0] && k[1] >= lo[1] && k[1] <= hi[1] &&
                       k[2] >= lo[2] && k[2] <= hi[2]))
          out.push_back(k);
      }
  }
}

void OccupiedIndex::clear() {
  chunks_.clear();
  cells_.clear();
  masks_.clear();
  cache_.fill(Slot{});
}

}  // namespace peral::mapping
