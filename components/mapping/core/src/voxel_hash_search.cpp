#include "voxel_hash_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace peral::mapping {

namespace {

float sqr_dist(const pcl::PointXYZ& a, const pcl::PointXYZ& b) {
  // FLANN's L2_Simple: float differences, squared and summed in float.
  const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

// Sort (index, distance) pairs by distance, ties by index.
void sort_by_distance(pcl::Indices& idx, std::vector<float>& d) {
  std::vector<std::size_t> p(idx.size());
  std::iota(p.begin(), p.end(), std::size_t{0});
  std::sort(p.begin(), p.end(), [&](std::size_t a, std::size_t b) {
    return d[a] != d[b] ? d[a] < d[b] : idx[a] < idx[b];
  });
  pcl::Indices i2(idx.size());
  std::vector<float> d2(d.size());
  for (std::size_t j = 0; j < p.size(); ++j) i2[j] = idx[p[j]], d2[j] = d[p[j]];
  idx.swap(i2);
  d.swap(d2);
}

}  // namespace

VoxelHashSearch::VoxelHashSearch(double cell, bool sorted)
    : pcl::search::Search<pcl::PointXYZ>("VoxelHashSearch", sorted), cell_(cell > 0 ? cell : 1.0) {}

std::int64_t VoxelHashSearch::cell_of(float v) const {
  return static_cast<std::int64_t>(std::floor(double(v) / cell_));
}

// 21 bits per axis; cells 2^21 apart share a key, which costs only extra distance tests.
std::uint64_t VoxelHashSearch::key(std::int64_t x, std::int64_t y, std::int64_t z) const {
  constexpr std::uint64_t m = (1u << 21) - 1;
  return (static_cast<std::uint64_t>(x) & m) | (static_cast<std::uint64_t>(y) & m) << 21 |
         (static_cast<std::uint64_t>(z) & m) << 42;
}

void VoxelHashSearch::setInputCloud(const PointCloudConstPtr& cloud,
                                    const IndicesConstPtr& indices) {
  input_ = cloud;
  indices_ = indices;
  order_.clear();
  cells_.clear();
  start_.clear();
  if (!cloud) return;
  // Searched points (finite ones, as KdTreeFLANN) with their cell coordinates.
  std::vector<int> idx;
  std::vector<std::array<std::int64_t, 3>> cc;
  auto add = [&](int i) {
    const auto& p = (*cloud)[static_cast<std::size_t>(i)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    idx.push_back(i);
    cc.push_back({cell_of(p.x), cell_of(p.y), cell_of(p.z)});
  };
  if (indices)
    for (const auto i : *indices) add(i);
  else
    for (int i = 0; i < static_cast<int>(cloud->size()); ++i) add(i);
  if (idx.empty()) return;
  std::int64_t hi[3];
  for (int a = 0; a < 3; ++a) {
    lo_[a] = hi[a] = cc[0][a];
    for (const auto& c : cc) lo_[a] = std::min(lo_[a], c[a]), hi[a] = std::max(hi[a], c[a]);
    n_[a] = hi[a] - lo_[a] + 1;
  }
  if (n_[0] <= kMaxDenseCells / n_[1] / n_[2]) {
    // Dense: counting sort by cell (stable: a cell's points keep their input order).
    const std::size_t cells = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
    start_.assign(cells + 1, 0);
    std::vector<std::uint32_t> cell(idx.size());
    for (std::size_t j = 0; j < idx.size(); ++j) {
      cell[j] = static_cast<std::uint32_t>(
          ((cc[j][2] - lo_[2]) * n_[1] + (cc[j][1] - lo_[1])) * n_[0] + (cc[j][0] - lo_[0]));
      ++start_[cell[j] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    order_.resize(idx.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t j = 0; j < idx.size(); ++j) order_[fill[cell[j]]++] = idx[j];
    return;
  }
  std::vector<std::pair<std::uint64_t, int>> keyed(idx.size());
  for (std::size_t j = 0; j < idx.size(); ++j)
    keyed[j] = {key(cc[j][0], cc[j][1], cc[j][2]), idx[j]};
  std::sort(keyed.begin(), keyed.end());
  order_.reserve(keyed.size());
  cells_.reserve(keyed.size());
  for (std::size_t j = 0; j < keyed.size();) {
    std::size_t e = j;
    while (e < keyed.size() && keyed[e].first == keyed[j].first)
      order_.push_back(keyed[e++].second);
    cells_.emplace(keyed[j].first,
                   std::make_pair(static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(e)));
    j = e;
  }
}

// f(j) for every order_ position j of the points in cells x0..x1 of row (y, z).
template <class F>
void VoxelHashSearch::visit(std::int64_t x0, std::int64_t x1, std::int64_t y, std::int64_t z,
                            F&& f) const {
  if (!start_.empty()) {
    y -= lo_[1], z -= lo_[2];
    if (y < 0 || y >= n_[1] || z < 0 || z >= n_[2]) return;
    x0 = std::max<std::int64_t>(x0 - lo_[0], 0);
    x1 = std::min<std::int64_t>(x1 - lo_[0], n_[0] - 1);
    if (x0 > x1) return;
    const std::size_t row = static_cast<std::size_t>((z * n_[1] + y) * n_[0]);
    for (std::uint32_t j = start_[row + x0], e = start_[row + x1 + 1]; j < e; ++j) f(j);
    return;
  }
  for (std::int64_t x = x0; x <= x1; ++x) {
    const auto it = cells_.find(key(x, y, z));
    if (it == cells_.end()) continue;
    for (std::uint32_t j = it->second.first; j < it->second.second; ++j) f(j);
  }
}

int VoxelHashSearch::radiusSearch(const pcl::PointXYZ& point, double radius,
                                  pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                                  unsigned int max_nn) const {
  k_indices.clear();
  k_sqr_distances.clear();
  if (!input_ || order_.empty() || !(radius > 0)) return 0;
  const float r2 = static_cast<float>(radius * radius);  // as PCL hands it to FLANN
  const std::int64_t reach = static_cast<std::int64_t>(std::ceil(radius / cell_));
  const std::int64_t cx = cell_of(point.x), cy = cell_of(point.y), cz = cell_of(point.z);
  const auto& pts = *input_;
  for (std::int64_t z = cz - reach; z <= cz + reach; ++z)
    for (std::int64_t y = cy - reach; y <= cy + reach; ++y)
      visit(cx - reach, cx + reach, y, z, [&](std::uint32_t j) {
        const int i = order_[j];
        const float d = sqr_dist(point, pts[static_cast<std::size_t>(i)]);
        if (d < r2) k_indices.push_back(i), k_sqr_distances.push_back(d);
      });
  if (sorted_results_ || (max_nn > 0 && k_indices.size() > max_nn))
    sort_by_distance(k_indices, k_sqr_distances);
  if (max_nn > 0 && k_indices.size() > max_nn)
    k_indices.resize(max_nn), k_sqr_distances.resize(max_nn);
  return static_cast<int>(k_indices.size());
}

int VoxelHashSearch::nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                                    std::vector<float>& k_sqr_distances) const {
  k_indices.clear();
  k_sqr_distances.clear();
  if (!input_ || k <= 0) return 0;
  for (const int i : order_) {
    k_indices.push_back(i);
    k_sqr_distances.push_back(sqr_dist(point, (*input_)[static_cast<std::size_t>(i)]));
  }
  sort_by_distance(k_indices, k_sqr_distances);
  const std::size_t n = std::min<std::size_t>(k_indices.size(), static_cast<std::size_t>(k));
  k_indices.resize(n);
  k_sqr_distances.resize(n);
  return static_cast<int>(n);
}

}  // namespace peral::mapping
