#include "peral/mapping/return_heights.hpp"

#include <cmath>

namespace peral::mapping {

namespace {

constexpr std::int64_t kHalf = std::int64_t{1} << 20;  // 21 bits per axis: +-52 km at 5 cm

std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (static_cast<std::uint64_t>(ix + kHalf) << 42) |
         (static_cast<std::uint64_t>(iy + kHalf) << 21) | static_cast<std::uint64_t>(iz + kHalf);
}

}  // namespace

ReturnHeights::ReturnHeights(const ReturnHeightsConfig& cfg)
    : cfg_(cfg), factor_(1.0 / cfg.voxel) {}

bool ReturnHeights::key(const Eigen::Vector3f& p, std::uint64_t& k) const {
  // OctoMap's coordToKey: floor(coordinate / resolution), in double, so that a return lands in
  // the voxel the map put it in even right at a boundary.
  std::int64_t i[3];
  for (int a = 0; a < 3; ++a) {
    const double s = std::floor(factor_ * double(p[a]));
    if (!(s >= double(-kHalf) && s < double(kHalf))) return false;  // also NaN
    i[a] = static_cast<std::int64_t>(s);
  }
  k = pack(i[0], i[1], i[2]);
  return true;
}

void ReturnHeights::add(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin) {
  const float rmin = float(cfg_.min_range), rmax = float(cfg_.max_range);
  const float zmin = float(cfg_.z_min), zmax = float(cfg_.z_max);
  for (const auto& p : points) {
    if (!(p.z() >= zmin && p.z() <= zmax)) continue;  // also drops NaN
    const float r = (p - origin).norm();
    if (!(r >= rmin && r <= rmax)) continue;
    std::uint64_t k;
    if (!key(p, k)) continue;
    auto it = cells_.find(k);
    if (it == cells_.end()) {
      if (cells_.size() >= cfg_.max_voxels) {
        ++dropped_;
        continue;
      }
      it = cells_.emplace(k, Cell{}).first;
    }
    auto& c = it->second;
    c.highest = std::max(c.highest, p.z());
    ++c.count;
    c.mean += (p.z() - c.mean) / float(c.count);  // running mean: no large float sums
  }
}

const ReturnHeights::Cell* ReturnHeights::find(const Eigen::Vector3f& p) const {
  std::uint64_t k;
  if (!key(p, k)) return nullptr;
  const auto it = cells_.find(k);
  return it == cells_.end() ? nullptr : &it->second;
}

float ReturnHeights::highest(const Eigen::Vector3f& p) const {
  const Cell* c = find(p);
  return c ? c->highest : kNone;
}

float ReturnHeights::mean(const Eigen::Vector3f& p) const {
  const Cell* c = find(p);
  return c ? c->mean : kNone;
}

void ReturnHeights::forget(const octomap::OcTreeKey& key) {
  constexpr std::int64_t kOctoHalf = 32768;  // OctoMap's tree_max_val at depth 16
  cells_.erase(pack(std::int64_t(key[0]) - kOctoHalf, std::int64_t(key[1]) - kOctoHalf,
                    std::int64_t(key[2]) - kOctoHalf));
}

void ReturnHeights::forget_freed(std::span<const VoxelChange> changes) {
  for (const auto& c : changes)
    if (c.from == VoxelState::Occupied && !c.occupied()) forget(c.key);
}

}  // namespace peral::mapping
