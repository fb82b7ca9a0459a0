#pragma once
// When was each voxel last hit? A frame number per voxel that ever held an endpoint, kept in
// dense 8^3-voxel blocks (2 KB) found by the block's Morton prefix: the mapper stamps every hit
// of a frame (Morton-sorted, so consecutive keys share a block and the hash lookup is cached)
// and asks it, a second later, whether a voxel was hit again since (see_through_after in
// occupancy_mapper.hpp). Blocks are never freed (the memory of the surfaces ever seen).
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace peral::mapping {

class LastHitIndex {
 public:
  static constexpr std::uint32_t kNever = 0;
  /// Voxel with Morton code `m` (morton.hpp) hit in frame `frame` (> kNever).
  void set(std::uint64_t m, std::uint32_t frame) { values_[find_or_add(m >> 9)][m & 511u] = frame; }
  /// Frame of its last hit, or kNever.
  std::uint32_t get(std::uint64_t m) const {
    const std::uint32_t s = find(m >> 9);
    return s == kNone ? kNever : values_[s][m & 511u];
  }
  std::size_t blocks() const { return values_.size(); }
  std::size_t memory_bytes() const { return values_.size() * sizeof(Block); }

 private:
  using Block = std::array<std::uint32_t, 512>;
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::uint32_t find(std::uint64_t block) const;  ///< kNone: never hit
  std::uint32_t find_or_add(std::uint64_t block);

  std::unordered_map<std::uint64_t, std::uint32_t> slots_;  ///< block prefix -> values_ index
  std::vector<Block> values_;
  mutable std::uint64_t cached_block_{~0ull};
  mutable std::uint32_t cached_slot_{kNone};
};

}  // namespace peral::mapping
