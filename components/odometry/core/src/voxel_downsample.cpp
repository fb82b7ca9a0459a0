#include "peral/odometry/voxel_downsample.hpp"

#include "peral/odometry/voxel_map.hpp"

namespace peral::odometry {

void VoxelDownsample::apply(const std::vector<Eigen::Vector3f>& pts,
                            std::vector<std::uint32_t>& keep) {
  keep.clear();
  if (res_ <= 0) {
    for (std::uint32_t i = 0; i < pts.size(); ++i) keep.push_back(i);
    return;
  }
  std::size_t buckets = 1024;
  while (buckets < pts.size() * 2) buckets <<= 1;
  if (keys_.size() < buckets) {
    keys_.assign(buckets, 0);
    stamp_.assign(buckets, 0);
    gen_ = 0;
  }
  if (++gen_ == 0) {  // wrapped: clear generations once
    std::fill(stamp_.begin(), stamp_.end(), 0);
    gen_ = 1;
  }
  const std::size_t mask = keys_.size() - 1;
  const float inv = static_cast<float>(1.0 / res_);
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    std::array<int, 3> c;
    if (!VoxelMap::voxel_coords(pts[i], inv, c)) {  // not finite or 1e30 m: no voxel, dropped
      ++refused_;
      continue;
    }
    const std::uint64_t key = VoxelMap::pack(c[0], c[1], c[2]);
    std::uint64_t h = key * 0x9E3779B97F4A7C15ULL;
    std::size_t s = static_cast<std::size_t>(h >> 20) & mask;
    bool found = false;
    while (stamp_[s] == gen_) {
      if (keys_[s] == key) {
        found = true;
        break;
      }
      s = (s + 1) & mask;
    }
    if (found) continue;
    stamp_[s] = gen_;
    keys_[s] = key;
    keep.push_back(i);
  }
}

}  // namespace peral::odometry
