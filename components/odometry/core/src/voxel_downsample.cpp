#include "peral/odometry/voxel_downsample.hpp"

#include <cmath>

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
    const auto& p = pts[i];
    const auto u = [](float v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v)) + (1 << 20)) &
             0x1FFFFF;
    };
    const std::uint64_t key = (u(p.x() * inv) << 42) | (u(p.y() * inv) << 21) | u(p.z() * inv);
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
