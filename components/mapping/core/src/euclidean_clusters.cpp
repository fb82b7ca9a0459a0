#include "peral/mapping/euclidean_clusters.hpp"

#include "floor_int.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

namespace peral::mapping {

namespace {

// Relative slack on the squared tolerance when choosing which column offsets and z windows to
// search: far above float rounding (~1e-7), so no pair the exact test would join is skipped.
constexpr double kSlack = 1e-5;

}  // namespace

EuclideanClusters::EuclideanClusters(double tolerance, double cell)
    : r2_(0.f), r_(0.0), cell_(cell > 0 ? cell : 0.05) {
  // PCL: the extraction casts the tolerance to float, the search squares it and rounds to float.
  r_ = static_cast<double>(static_cast<float>(tolerance));
  r2_ = static_cast<float>(r_ * r_);
}

int EuclideanClusters::find(int i) {
  while (parent_[static_cast<std::size_t>(i)] != i) {
    auto& p = parent_[static_cast<std::size_t>(i)];
    p = parent_[static_cast<std::size_t>(p)];  // path halving
    i = p;
  }
  return i;
}

void EuclideanClusters::join(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent_[static_cast<std::size_t>(a)] = b;
}

int EuclideanClusters::column_at(std::int64_t x, std::int64_t y) const {
  if (dense_) {
    x -= x0_, y -= y0_;
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return -1;
    return static_cast<int>(y * nx_ + x);
  }
  const auto it = sparse_.find((x << 32) ^ (y & 0xffffffffLL));
  return it == sparse_.end() ? -1 : static_cast<int>(it->second);
}

// Join the close pairs between columns a and b (both sorted by z; `same`: a == b, each pair once).
void EuclideanClusters::join_columns(const std::vector<Eigen::Vector3f>& pts, std::uint32_t a,
                                     std::uint32_t b, bool same) {
  const float w = static_cast<float>(r_ * (1.0 + kSlack));
  const std::uint32_t a0 = start_[a], a1 = start_[a + 1], b1 = start_[b + 1];
  std::uint32_t lo = start_[b];
  for (std::uint32_t i = a0; i < a1; ++i) {
    const int pi = static_cast<int>(order_[i]);
    const Eigen::Vector3f& p = pts[static_cast<std::size_t>(pi)];
    std::uint32_t k = same ? i + 1 : lo;
    if (!same) {
      while (lo < b1 && pts[order_[lo]].z() < p.z() - w) ++lo;
      k = lo;
    }
    for (; k < b1; ++k) {
      const Eigen::Vector3f& q = pts[order_[k]];
      if (q.z() > p.z() + w) break;
      // FLANN's L2 test as PCL's kd-tree search makes it: float differences, squared, summed.
      const float dx = p.x() - q.x(), dy = p.y() - q.y(), dz = p.z() - q.z();
      if (dx * dx + dy * dy + dz * dz < r2_) join(pi, static_cast<int>(order_[k]));
    }
  }
}

bool EuclideanClusters::lattice_test(double dev, std::int64_t z_levels) {
  // Points within kLatticeDev cells of voxel centres move a pair's distance by at most
  // 2 sqrt(3) kLatticeDev cells; with the tolerance that far from every lattice distance
  // sqrt(m) cells, the float test's answer is the lattice's: m <= reach2_.
  if (dev > kLatticeDev * cell_ || z_levels > 64) return false;
  const double rc = r_ / cell_, margin = 4 * kLatticeDev;
  reach2_ = static_cast<std::int64_t>(std::floor(rc * rc));
  while (reach2_ > 0 && double(reach2_) >= rc * rc) --reach2_;  // strictly closer than r
  return std::sqrt(double(reach2_)) + margin < rc && std::sqrt(double(reach2_ + 1)) - margin > rc;
}

std::size_t EuclideanClusters::extract(const std::vector<Eigen::Vector3f>& pts) {
  const std::size_t n = pts.size();
  spans_.clear();
  members_.clear();
  lattice_ = false;
  if (n == 0) return 0;

  // 1. XY column of every finite point, and how far points lie from voxel centres.
  cx_.resize(n);
  cy_.resize(n);
  cz_.resize(n);
  col_of_.assign(n, ~0u);
  double dev = 0, dev_z = 0;
  std::int64_t hi_x = 0, hi_y = 0, z0 = 0, hi_z = 0;
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = pts[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
    const auto ix = floor_int(double(p.x()) / cell_), iy = floor_int(double(p.y()) / cell_),
               iz = floor_int(double(p.z()) / cell_);
    const double fx = double(ix), fy = double(iy), fz = double(iz);
    dev = std::max({dev, std::abs(double(p.x()) - (fx + 0.5) * cell_),
                    std::abs(double(p.y()) - (fy + 0.5) * cell_)});
    dev_z = std::max(dev_z, std::abs(double(p.z()) - (fz + 0.5) * cell_));
    cx_[i] = ix;
    cy_[i] = iy;
    cz_[i] = iz;
    if (!any) x0_ = hi_x = cx_[i], y0_ = hi_y = cy_[i], z0 = hi_z = cz_[i], any = true;
    x0_ = std::min(x0_, cx_[i]), hi_x = std::max(hi_x, cx_[i]);
    y0_ = std::min(y0_, cy_[i]), hi_y = std::max(hi_y, cy_[i]);
    z0 = std::min(z0, cz_[i]), hi_z = std::max(hi_z, cz_[i]);
  }
  std::size_t columns = 0;
  if (any) {
    nx_ = hi_x - x0_ + 1;
    ny_ = hi_y - y0_ + 1;
    dense_ = nx_ <= kMaxDenseColumns / ny_;
    sparse_.clear();
    keys_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(pts[i].x()) || !std::isfinite(pts[i].y()) || !std::isfinite(pts[i].z()))
        continue;
      if (dense_) {
        col_of_[i] = static_cast<std::uint32_t>((cy_[i] - y0_) * nx_ + (cx_[i] - x0_));
      } else {
        const std::int64_t key = (cx_[i] << 32) ^ (cy_[i] & 0xffffffffLL);
        const auto [it, fresh] = sparse_.try_emplace(key, static_cast<std::uint32_t>(keys_.size()));
        if (fresh) keys_.push_back(key);
        col_of_[i] = it->second;
      }
    }
    columns = dense_ ? static_cast<std::size_t>(nx_ * ny_) : keys_.size();
    lattice_ = lattice_test(std::max(dev, dev_z), hi_z - z0 + 1);
  }

  // 2. Points grouped by column (counting sort).
  start_.assign(columns + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (col_of_[i] != ~0u) ++start_[col_of_[i] + 1];
  for (std::size_t c = 0; c < columns; ++c) start_[c + 1] += start_[c];
  order_.resize(start_[columns]);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (col_of_[i] != ~0u) order_[fill_[col_of_[i]]++] = static_cast<std::uint32_t>(i);

  // 3. Join: voxel segments on the lattice, point pairs otherwise; root_[i]: point i's root.
  if (lattice_)
    join_lattice(columns, z0);
  else
    join_points(pts, columns, dev);

  // 4. Clusters in order of their lowest index, members ascending (PCL's output before its sort).
  label_.assign(parent_.size(), -1);
  for (std::size_t i = 0; i < n; ++i) {
    auto& l = label_[static_cast<std::size_t>(root_[i])];
    if (l < 0) {
      l = static_cast<int>(spans_.size());
      spans_.push_back({});
    }
    ++spans_[static_cast<std::size_t>(l)].size;
  }
  std::uint32_t begin = 0;
  for (auto& s : spans_) s.begin = begin, begin += s.size;
  members_.resize(n);
  fill_.resize(spans_.size());
  for (std::size_t l = 0; l < spans_.size(); ++l) fill_[l] = spans_[l].begin;
  for (std::size_t i = 0; i < n; ++i)
    members_[fill_[static_cast<std::size_t>(label_[static_cast<std::size_t>(root_[i])])]++] =
        static_cast<int>(i);
  // 5. PCL's final ordering, by the same call: std::sort over the reversed list by size. Its
  //    order among equal sizes is that algorithm's, reproduced by running it on the same sizes.
  std::sort(spans_.rbegin(), spans_.rend(),
            [](const Span& a, const Span& b) { return a.size < b.size; });
  return spans_.size();
}

std::int64_t EuclideanClusters::column_x(std::size_t c) const {
  return dense_ ? x0_ + static_cast<std::int64_t>(c) % nx_ : keys_[c] >> 32;
}
std::int64_t EuclideanClusters::column_y(std::size_t c) const {
  return dense_ ? y0_ + static_cast<std::int64_t>(c) / nx_
                : static_cast<std::int32_t>(keys_[c] & 0xffffffffLL);
}

// Any points: each column sorted by z, close pairs joined within it and with the forward
// neighbour columns that can hold a point within the tolerance (per axis, two points d columns
// apart are at least |d| * cell - 2 * dev apart). Union-find over points.
void EuclideanClusters::join_points(const std::vector<Eigen::Vector3f>& pts, std::size_t columns,
                                    double dev) {
  const std::size_t n = pts.size();
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0);
  for (std::size_t c = 0; c < columns; ++c)
    if (start_[c + 1] - start_[c] > 1)
      std::sort(order_.begin() + start_[c], order_.begin() + start_[c + 1],
                [&pts](std::uint32_t a, std::uint32_t b) {
                  return pts[a].z() != pts[b].z() ? pts[a].z() < pts[b].z() : a < b;
                });
  std::vector<std::pair<std::int64_t, std::int64_t>> offsets;
  const auto reach = static_cast<std::int64_t>(std::ceil((r_ + 2 * dev) / cell_));
  const double limit = double(r2_) * (1.0 + kSlack);
  auto gap = [&](std::int64_t d) { return std::max(0.0, double(std::abs(d)) * cell_ - 2 * dev); };
  for (std::int64_t dy = 0; dy <= reach; ++dy)
    for (std::int64_t dx = -reach; dx <= reach; ++dx)
      if ((dy > 0 || dx > 0) && gap(dx) * gap(dx) + gap(dy) * gap(dy) < limit)
        offsets.emplace_back(dx, dy);
  for (std::size_t c = 0; c < columns; ++c) {
    if (start_[c] == start_[c + 1]) continue;
    const std::int64_t x = column_x(c), y = column_y(c);
    const auto cc = static_cast<std::uint32_t>(c);
    join_columns(pts, cc, cc, true);
    for (const auto& [dx, dy] : offsets) {
      const int nb = column_at(x + dx, y + dy);
      if (nb >= 0 &&
          start_[static_cast<std::size_t>(nb)] != start_[static_cast<std::size_t>(nb) + 1])
        join_columns(pts, cc, static_cast<std::uint32_t>(nb), false);
    }
  }
  root_.resize(n);
  for (std::size_t i = 0; i < n; ++i) root_[i] = find(static_cast<int>(i));
}

// Voxel centres: two voxels join when their offset o (in voxels) has |o|^2 <= reach2_. A column
// is a 64-level bit mask split into segments (runs whose set levels are at most the column's own
// reach apart, so each segment is connected); segments of neighbour columns (dx, dy) join when
// one, dilated by the z reach left at that offset, meets the other. Union-find over segments;
// a point takes its voxel's segment (duplicates share it: they are 0 apart).
void EuclideanClusters::join_lattice(std::size_t columns, std::int64_t z0) {
  const std::size_t n = cz_.size();
  auto zreach = [&](std::int64_t dx, std::int64_t dy) {
    const std::int64_t left = reach2_ - dx * dx - dy * dy;
    std::int64_t k = 0;
    while ((k + 1) * (k + 1) <= left) ++k;
    return left < 0 ? std::int64_t{-1} : k;
  };
  auto dilate = [](std::uint64_t m, std::int64_t k) {
    std::uint64_t d = m;
    for (std::int64_t j = 1; j <= k; ++j) d |= (m << j) | (m >> j);
    return d;
  };
  // Segments per non-empty column (the points are grouped by column, in column order): a
  // column's segments are contiguous from seg_first_[c], each tagged with its column.
  const std::int64_t own = zreach(0, 0);
  seg_first_.assign(columns, ~0u);
  seg_mask_.clear();
  seg_col_.clear();
  for (std::size_t j = 0; j < order_.size();) {
    const std::uint32_t c = col_of_[order_[j]];
    std::uint64_t m = 0;
    for (; j < order_.size() && col_of_[order_[j]] == c; ++j) m |= 1ull << (cz_[order_[j]] - z0);
    seg_first_[c] = static_cast<std::uint32_t>(seg_mask_.size());
    std::int64_t last = -1000;
    while (m) {
      const int b = __builtin_ctzll(m);
      m &= m - 1;
      if (b - last > own) seg_mask_.push_back(0), seg_col_.push_back(c);
      seg_mask_.back() |= 1ull << b;
      last = b;
    }
  }
  const auto segments = static_cast<std::uint32_t>(seg_mask_.size());
  parent_.resize(segments + n);  // + n: non-finite points, each its own
  std::iota(parent_.begin(), parent_.end(), 0);
  std::vector<std::tuple<std::int64_t, std::int64_t, std::int64_t>> offsets;
  const auto reach = static_cast<std::int64_t>(std::floor(std::sqrt(double(reach2_))));
  for (std::int64_t dy = 0; dy <= reach; ++dy)
    for (std::int64_t dx = -reach; dx <= reach; ++dx)
      if ((dy > 0 || dx > 0) && zreach(dx, dy) >= 0) offsets.emplace_back(dx, dy, zreach(dx, dy));
  for (std::uint32_t s0 = 0; s0 < segments;) {
    const std::uint32_t c = seg_col_[s0];
    std::uint32_t s1 = s0 + 1;
    while (s1 < segments && seg_col_[s1] == c) ++s1;
    const std::int64_t x = column_x(c), y = column_y(c);
    for (const auto& [dx, dy, k] : offsets) {
      const int nb = column_at(x + dx, y + dy);
      if (nb < 0 || seg_first_[static_cast<std::size_t>(nb)] == ~0u) continue;
      const auto b_col = static_cast<std::uint32_t>(nb);
      for (std::uint32_t a = s0; a < s1; ++a) {
        const std::uint64_t d = dilate(seg_mask_[a], k);
        for (std::uint32_t b = seg_first_[b_col]; b < segments && seg_col_[b] == b_col; ++b)
          if (d & seg_mask_[b]) join(static_cast<int>(a), static_cast<int>(b));
      }
    }
    s0 = s1;
  }
  root_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = col_of_[i];
    if (c == ~0u) {
      root_[i] = find(static_cast<int>(segments + i));
      continue;
    }
    const std::uint64_t bit = 1ull << (cz_[i] - z0);
    std::uint32_t s = seg_first_[c];
    while (!(seg_mask_[s] & bit)) ++s;
    root_[i] = find(static_cast<int>(s));
  }
}

}  // namespace peral::mapping
