#include "peral/odometry/voxel_map.hpp"

#include <algorithm>
#include <cmath>

namespace peral::odometry {
namespace {

constexpr std::uint64_t kEmpty = ~0ULL;

std::size_t hash_key(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  return static_cast<std::size_t>(k);
}

}  // namespace

VoxelMap::VoxelMap(VoxelMapConfig cfg)
    : cfg_(cfg), inv_res_(static_cast<float>(1.0 / cfg.resolution)) {
  cfg_.max_points_per_voxel = std::max(1, cfg_.max_points_per_voxel);
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int l1 = std::abs(x) + std::abs(y) + std::abs(z);
        if ((cfg_.neighbourhood <= 7 && l1 > 1) ||
            (cfg_.neighbourhood > 7 && cfg_.neighbourhood < 27 && l1 > 2))
          continue;
        offsets_.push_back({x, y, z});
      }
  // Centre first: most neighbours come from there.
  std::stable_sort(offsets_.begin(), offsets_.end(), [](const auto& a, const auto& b) {
    return std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]) <
           std::abs(b[0]) + std::abs(b[1]) + std::abs(b[2]);
  });
  rehash(1 << 14);
}

std::uint64_t VoxelMap::pack(int x, int y, int z) {
  const auto u = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

bool VoxelMap::voxel_coords(const Eigen::Vector3f& p, float inv_res, std::array<int, 3>& c) {
  constexpr float lim = static_cast<float>(kKeyRange);  // exact in a float (< 2^24)
  std::array<int, 3> v{};
  for (int a = 0; a < 3; ++a) {
    const float s = p[a] * inv_res;
    if (!(s > -lim && s < lim)) return false;  // NaN fails both comparisons
    v[static_cast<std::size_t>(a)] = static_cast<int>(std::floor(s));
  }
  c = v;
  return true;
}

bool VoxelMap::key_of(const Eigen::Vector3f& p, std::uint64_t& key) const {
  std::array<int, 3> c;
  if (!voxel_coords(p, inv_res_, c)) return false;
  key = pack(c[0], c[1], c[2]);
  return true;
}

int VoxelMap::find(std::uint64_t key) const {
  const std::size_t mask = tkeys_.size() - 1;
  for (std::size_t i = hash_key(key) & mask;; i = (i + 1) & mask) {
    if (tkeys_[i] == key) return tvals_[i];
    if (tkeys_[i] == kEmpty) return -1;
  }
}

void VoxelMap::table_insert(std::uint64_t key, int idx) {
  const std::size_t mask = tkeys_.size() - 1;
  std::size_t i = hash_key(key) & mask;
  while (tkeys_[i] != kEmpty) i = (i + 1) & mask;
  tkeys_[i] = key;
  tvals_[i] = idx;
}

void VoxelMap::rehash(std::size_t buckets) {
  tkeys_.assign(buckets, kEmpty);
  tvals_.assign(buckets, -1);
  for (std::size_t i = 0; i < voxels_.size(); ++i)
    table_insert(voxels_[i].key, static_cast<int>(i));
}

void VoxelMap::insert(const std::vector<Eigen::Vector3f>& world_points) {
  const float min_d2 = static_cast<float>(cfg_.min_point_dist * cfg_.min_point_dist);
  const float res = static_cast<float>(cfg_.resolution);
  for (const auto& p : world_points) {
    std::uint64_t key;
    if (!key_of(p, key)) {
      ++refused_;
      continue;
    }
    int idx = find(key);
    if (idx < 0) {
      if ((voxels_.size() + 1) * 2 > tkeys_.size()) rehash(tkeys_.size() * 2);  // load <= 0.5
      idx = static_cast<int>(voxels_.size());
      const Eigen::Vector3f c = ((p * inv_res_).array().floor() + 0.5f).matrix() * res;
      voxels_.push_back({key, c, {}});
      voxels_.back().pts.reserve(4);
      table_insert(key, idx);
    }
    auto& v = voxels_[static_cast<std::size_t>(idx)];
    if (static_cast<int>(v.pts.size()) >= cfg_.max_points_per_voxel) continue;
    bool near = false;
    for (const auto& q : v.pts)
      if ((q - p).squaredNorm() < min_d2) {
        near = true;
        break;
      }
    if (near) continue;
    v.pts.push_back(p);
    ++num_points_;
  }
}

void VoxelMap::knn(const Eigen::Vector3f& q, int k, float max_d2, Knn& out) const {
  k = std::clamp(k, 1, kMaxK);
  out.n = 0;
  std::array<int, 3> c;
  if (!voxel_coords(q, inv_res_, c)) return;
  // Distance from q to the lower / upper face of its voxel per axis, less a slack far above the
  // float rounding of the voxel assignment and of d2 (~1e-7 of the coordinate): a lower bound
  // of the distance to any point of a neighbour voxel.
  const float res = static_cast<float>(cfg_.resolution);
  float below[3], above[3];
  for (int a = 0; a < 3; ++a) {
    const float slack = 1e-4f + 1e-6f * std::abs(q[a]);
    below[a] = std::max(0.0f, q[a] - static_cast<float>(c[a]) * res - slack);
    above[a] = std::max(0.0f, static_cast<float>(c[a] + 1) * res - q[a] - slack);
  }
  for (const auto& o : offsets_) {
    // A voxel none of whose points could enter the result is skipped before its lookup: the
    // same points are inserted in the same order as without the bound, so the result is
    // identical.
    float lb2 = 0.0f;
    for (int a = 0; a < 3; ++a) {
      const float g = o[a] < 0 ? below[a] : o[a] > 0 ? above[a] : 0.0f;
      lb2 += g * g;
    }
    if (lb2 > max_d2 || (out.n == k && lb2 >= out.d2[k - 1])) continue;
    const int idx = find(pack(c[0] + o[0], c[1] + o[1], c[2] + o[2]));
    if (idx < 0) continue;
    for (const auto& p : voxels_[static_cast<std::size_t>(idx)].pts) {
      const float d2 = (p - q).squaredNorm();
      if (d2 > max_d2 || (out.n == k && d2 >= out.d2[k - 1])) continue;
      // Insertion into the small sorted array.
      int j = out.n < k ? out.n++ : k - 1;
      while (j > 0 && out.d2[j - 1] > d2) {
        out.d2[j] = out.d2[j - 1];
        out.pts[j] = out.pts[j - 1];
        --j;
      }
      out.d2[j] = d2;
      out.pts[j] = p;
    }
  }
}

std::size_t VoxelMap::prune(const Eigen::Vector3d& centre) {
  const Eigen::Vector3f c = centre.cast<float>();
  const float r2 = static_cast<float>(cfg_.radius * cfg_.radius);
  const std::size_t before = voxels_.size();
  std::size_t removed_pts = 0;
  auto keep_end = std::remove_if(voxels_.begin(), voxels_.end(), [&](const Voxel& v) {
    const bool far = (v.centre - c).squaredNorm() > r2;
    if (far) removed_pts += v.pts.size();
    return far;
  });
  voxels_.erase(keep_end, voxels_.end());
  const std::size_t removed = before - voxels_.size();
  if (removed > 0) {
    num_points_ -= removed_pts;
    rehash(tkeys_.size());
  }
  return removed;
}

void VoxelMap::clear() {
  voxels_.clear();
  num_points_ = 0;
  rehash(1 << 14);
}

std::size_t VoxelMap::memory_bytes() const {
  std::size_t b =
      tkeys_.size() * (sizeof(std::uint64_t) + sizeof(int)) + voxels_.capacity() * sizeof(Voxel);
  for (const auto& v : voxels_) b += v.pts.capacity() * sizeof(Eigen::Vector3f);
  return b;
}

}  // namespace peral::odometry
