#include "peral/mapping/last_hit_index.hpp"

namespace peral::mapping {

std::uint32_t LastHitIndex::find(std::uint64_t block) const {
  if (block != cached_block_) {
    const auto it = slots_.find(block);
    cached_block_ = block;
    cached_slot_ = it == slots_.end() ? kNone : it->second;
  }
  return cached_slot_;
}

std::uint32_t LastHitIndex::find_or_add(std::uint64_t block) {
  std::uint32_t s = find(block);
  if (s == kNone) {
    s = static_cast<std::uint32_t>(values_.size());
    values_.emplace_back();
    values_.back().fill(kNever);
    slots_.emplace(block, s);
    cached_slot_ = s;  // (find() cached kNone for it)
  }
  return s;
}

}  // namespace peral::mapping
