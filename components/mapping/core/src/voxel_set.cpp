#include "peral/mapping/voxel_set.hpp"

#include <algorithm>
#include <cmath>

#include "sort_unique.hpp"

namespace peral::mapping {

namespace {
constexpr int kMaxVal = 32768;  // octomap tree_max_val for depth 16
}

bool VoxelSet::key_of(double res, double x, double y, double z, std::uint64_t& key) {
  const double c[3] = {x, y, z};
  std::uint64_t k[3];
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c[i])) return false;
    const double s = std::floor(c[i] * (1.0 / res));  // same rounding as OcTree::coordToKey
    if (s < -kMaxVal || s >= kMaxVal) return false;
    k[i] = static_cast<std::uint64_t>(static_cast<std::int64_t>(s) + kMaxVal);
  }
  key = (k[0] << 32) | (k[1] << 16) | k[2];
  return true;
}

void VoxelSet::assign(std::vector<std::uint64_t> keys) {
  std::vector<std::uint64_t> tmp;
  sort_unique(keys, tmp);  // radix: a reference map holds millions of keys
  keys_ = std::move(keys);
}

VoxelSet VoxelSet::from_points(const std::vector<Eigen::Vector3f>& pts, double resolution,
                               std::size_t* dropped) {
  VoxelSet s(resolution);
  std::vector<std::uint64_t> keys;
  keys.reserve(pts.size());
  std::size_t bad = 0;
  for (const auto& p : pts) {
    std::uint64_t k;
    if (key_of(resolution, p.x(), p.y(), p.z(), k))
      keys.push_back(k);
    else
      ++bad;
  }
  if (dropped) *dropped = bad;
  s.assign(std::move(keys));
  return s;
}

bool VoxelSet::from_octree(const octomap::OcTree& tree, double resolution, VoxelSet& out,
                           std::string* why) {
  const double tres = tree.getResolution();
  if (resolution < tres * (1.0 - 1e-9)) {
    if (why)
      *why = "evaluation resolution " + std::to_string(resolution) +
             " m is finer than the map resolution " + std::to_string(tres) +
             " m (a coarse voxel cannot be split); use >= " + std::to_string(tres);
    return false;
  }
  const bool same = std::abs(resolution - tres) < 1e-9 * tres;
  std::vector<std::uint64_t> keys;
  keys.reserve(tree.getNumLeafNodes());
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n =
        std::max(1, static_cast<int>(std::lround(size / tres)));  // pruned leaf: n^3 voxels
    const octomap::point3d c = it.getCoordinate();
    const double lo[3] = {c.x() - size / 2, c.y() - size / 2, c.z() - size / 2};
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const double x = lo[0] + (i + 0.5) * tres, y = lo[1] + (j + 0.5) * tres,
                       z = lo[2] + (k + 0.5) * tres;
          std::uint64_t key;
          if (same) {
            key = pack(tree.coordToKey(x, y, z));
          } else if (!key_of(resolution, x, y, z, key)) {
            continue;
          }
          keys.push_back(key);
        }
  }
  out = VoxelSet(resolution);
  out.assign(std::move(keys));
  return true;
}

VoxelSet VoxelSet::rekeyed(double resolution) const {
  if (std::abs(resolution - res_) < 1e-12) return *this;
  VoxelSet s(resolution);
  std::vector<std::uint64_t> keys;
  keys.reserve(keys_.size());
  for (auto k : keys_) {
    const auto c = centre(k);
    std::uint64_t nk;
    if (key_of(resolution, c.x(), c.y(), c.z(), nk)) keys.push_back(nk);
  }
  s.assign(std::move(keys));
  return s;
}

bool VoxelSet::contains(std::uint64_t key) const {
  return std::binary_search(keys_.begin(), keys_.end(), key);
}

std::size_t VoxelSet::intersection_size(const VoxelSet& other) const {
  std::size_t n = 0;
  auto a = keys_.begin(), b = other.keys_.begin();
  while (a != keys_.end() && b != other.keys_.end()) {
    if (*a < *b)
      ++a;
    else if (*b < *a)
      ++b;
    else {
      ++n;
      ++a;
      ++b;
    }
  }
  return n;
}

VoxelSet VoxelSet::band(double z_min, double z_max) const {
  VoxelSet s(res_);
  for (auto k : keys_) {
    const double z = centre(k).z();
    if (z >= z_min && z <= z_max) s.keys_.push_back(k);  // stays sorted
  }
  return s;
}

Eigen::Vector3d VoxelSet::centre(std::uint64_t key) const {
  const auto k = unpack(key);
  return {(static_cast<int>(k[0]) - kMaxVal + 0.5) * res_,
          (static_cast<int>(k[1]) - kMaxVal + 0.5) * res_,
          (static_cast<int>(k[2]) - kMaxVal + 0.5) * res_};
}

std::vector<Eigen::Vector3f> VoxelSet::centres() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(keys_.size());
  for (auto k : keys_) out.push_back(centre(k).cast<float>());
  return out;
}

}  // namespace peral::mapping
