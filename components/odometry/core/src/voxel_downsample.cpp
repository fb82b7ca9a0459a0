#include "peral/odometry/voxel_downsample.hpp"

#include "peral/odometry/voxel_map.hpp"

namespace peral::odometry {

// Fibonacci hashing: the top bits of the product depend on every bit of the key (the low ones
// would ignore x entirely).
inline std::size_t VoxelDownsample::slot_of(std::uint64_t key) const {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
}

void VoxelDownsample::apply(const std::vector<Eigen::Vector3f>& pts,
                            std::vector<std::uint32_t>& keep) {
  keep.clear();
  if (res_ <= 0) {  // no downsampling, but a NaN is still no point
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      if (pts[i].allFinite())
        keep.push_back(i);
      else
        ++refused_;
    }
    return;
  }
  if (table_.empty()) table_.assign(std::size_t{1} << (64 - shift_), Slot{0, 0});
  if (++gen_ == 0) {  // wrapped: clear generations once
    for (auto& t : table_) t.gen = 0;
    gen_ = 1;
  }
  used_ = 0;
  // Keys first (no key: ~0, never a packed key), then the probes, each asking for the slot of
  // the probe kAhead points later: the table is cold at every frame in the stack.
  const float inv = static_cast<float>(1.0 / res_);
  keys_.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::array<int, 3> c;
    if (!VoxelMap::voxel_coords(pts[i], inv, c)) {  // not finite or 1e30 m: no voxel, dropped
      ++refused_;
      keys_[i] = ~0ULL;
    } else {
      keys_[i] = VoxelMap::pack(c[0], c[1], c[2]);
    }
  }
  constexpr std::size_t kAhead = 8;
  std::uint64_t last = ~0ULL;  // consecutive points mostly share a voxel: no probe for those
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    if (i + kAhead < pts.size() && keys_[i + kAhead] != ~0ULL)
      __builtin_prefetch(&table_[slot_of(keys_[i + kAhead])]);
    const std::uint64_t key = keys_[i];
    if (key == ~0ULL) continue;
    if (key == last) continue;  // the previous point's voxel: already kept
    last = key;
    const std::size_t mask = table_.size() - 1;
    std::size_t s = slot_of(key);
    bool found = false;
    while (table_[s].gen == gen_) {
      if (table_[s].key == key) {
        found = true;
        break;
      }
      s = (s + 1) & mask;
    }
    if (found) continue;
    table_[s] = {key, gen_};
    keep.push_back(i);
    if (++used_ * 2 > table_.size()) grow();
  }
}

void VoxelDownsample::grow() {
  std::vector<Slot> old(table_.size() * 2, Slot{0, 0});
  --shift_;
  old.swap(table_);
  const std::size_t mask = table_.size() - 1;
  for (const auto& t : old) {
    if (t.gen != gen_) continue;
    std::size_t s = slot_of(t.key);
    while (table_[s].gen == gen_) s = (s + 1) & mask;
    table_[s] = t;
  }
}

}  // namespace peral::odometry
