#include "peral/mapping/ground_target_detector.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>
#include <span>
#include <unordered_map>

#include "floor_int.hpp"
#include "peral/mapping/euclidean_clusters.hpp"

namespace peral::mapping {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::size_t kMaxCells = 4'000'000;  // 400 m x 400 m at 0.2 m; larger inputs are refused

struct Cell {
  float zmin{std::numeric_limits<float>::infinity()};  ///< centre of the lowest voxel [m]
  float ground{kNaN};  ///< local ground height (voxel centres), NaN = unknown
  bool is_ground{false};
  int tall{0};  ///< voxels between band_max and clearance_max
};

struct Grid {
  double x0{0}, y0{0}, cell{0.2};
  int nx{0}, ny{0};
  std::vector<Cell> cells;
  int index(float x, float y) const {
    const auto ix = floor_int((x - x0) / cell), iy = floor_int((y - y0) / cell);
    return (ix < 0 || iy < 0 || ix >= nx || iy >= ny) ? -1 : static_cast<int>(iy * nx + ix);
  }
  Eigen::Vector2d centre(int i) const {
    return {x0 + (i % nx + 0.5) * cell, y0 + (i / nx + 0.5) * cell};
  }
};

/// Grow ground cells from seeds near the floor height through slope-limited steps.
std::size_t grow_ground(Grid& g, const DetectorConfig& cfg) {
  const double tan_slope = std::tan(cfg.max_slope_deg * M_PI / 180.0);
  std::deque<int> queue;
  for (int i = 0; i < static_cast<int>(g.cells.size()); ++i) {
    auto& c = g.cells[i];
    if (std::isfinite(c.zmin) && std::abs(c.zmin - cfg.floor_height) <= cfg.seed_tolerance) {
      c.is_ground = true;
      queue.push_back(i);
    }
  }
  std::size_t n = queue.size();
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    const int ix = i % g.nx, iy = i / g.nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) continue;
        auto& nb = g.cells[jy * g.nx + jx];
        if (nb.is_ground || !std::isfinite(nb.zmin)) continue;
        const double step = g.cell * std::hypot(dx, dy) * tan_slope + cfg.step_tolerance;
        if (std::abs(nb.zmin - g.cells[i].zmin) > step) continue;
        nb.is_ground = true;
        queue.push_back(jy * g.nx + jx);
        ++n;
      }
  }
  return n;
}

/// Ground height under a non-ground cell: least-squares plane through ground cells nearby, of
/// their lowest voxel centres and (second value) of their surface heights, `zsurf(cell)` (NaN:
/// none, the voxel centre stands for it). The two are solved together but independently: the
/// first value does not depend on the second's inputs.
template <class Zsurf>
std::pair<float, float> fit_ground(const Grid& g, int i, double radius, Zsurf&& zsurf) {
  const Eigen::Vector2d c = g.centre(i);
  const int r = static_cast<int>(std::ceil(radius / g.cell));
  const int ix = i % g.nx, iy = i / g.nx;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> b = Eigen::Matrix<double, 3, 2>::Zero();
  int n = 0;
  Eigen::Vector2d zsum = Eigen::Vector2d::Zero();
  for (int jy = std::max(0, iy - r); jy <= std::min(g.ny - 1, iy + r); ++jy)
    for (int jx = std::max(0, ix - r); jx <= std::min(g.nx - 1, ix + r); ++jx) {
      const auto& nb = g.cells[jy * g.nx + jx];
      if (!nb.is_ground) continue;
      const Eigen::Vector2d p = g.centre(jy * g.nx + jx) - c;
      if (p.norm() > radius) continue;
      const Eigen::Vector3d row(1.0, p.x(), p.y());
      const float zs = zsurf(jy * g.nx + jx);
      const Eigen::Vector2d z(nb.zmin, std::isnan(zs) ? nb.zmin : zs);
      A += row * row.transpose();
      b += row * z.transpose();
      zsum += z;
      ++n;
    }
  if (n == 0) return {kNaN, kNaN};
  if (n >= 6) {
    Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() == Eigen::Success && std::abs(ldlt.vectorD().minCoeff()) > 1e-6 * n) {
      const Eigen::Matrix<double, 3, 2> x = ldlt.solve(b);
      if (x.allFinite())  // plane values at the cell centre
        return {static_cast<float>(x(0, 0)), static_cast<float>(x(0, 1))};
    }
  }
  return {static_cast<float>(zsum[0] / n), static_cast<float>(zsum[1] / n)};
}

/// The ground's surface heights from the returns (ReturnHeights), per cell: the mean return height
/// in the cell's lowest voxels (a floor scatters its returns about its height) and the local
/// ground from those. Only the cells under a candidate that passed the box test read them, so they
/// are computed on first use (same values, same order of the running mean, as computed eagerly).
class GroundSurface {
 public:
  GroundSurface(const Grid& g, const std::vector<Eigen::Vector3f>& occupied,
                const std::vector<int>& cell_of, const ReturnHeights* heights, double fit_radius)
      : g_(g), pts_(occupied), cell_of_(cell_of), heights_(heights), radius_(fit_radius) {}
  /// Mean return height in the cell's lowest voxels; NaN: no returns kept there (or no heights).
  float zsurf(int cell) {
    if (!heights_) return kNaN;
    if (state_.empty()) index();
    const auto c = static_cast<std::size_t>(cell);
    if (state_[c] & 1u) return zsurf_[c];
    state_[c] |= 1u;
    float z = kNaN;
    int n = 0;
    for (std::uint32_t j = start_[c]; j < start_[c + 1]; ++j) {
      const float m = heights_->mean(pts_[lowest_[j]]);
      if (std::isnan(m)) continue;
      z = n == 0 ? m : z + (m - z) / float(n + 1);
      ++n;
    }
    return zsurf_[c] = z;
  }
  /// Local ground of the cell from the surface heights [m] (NaN: the cell holds no voxel).
  float ground(int cell) {
    if (state_.empty()) index();
    const auto c = static_cast<std::size_t>(cell);
    if (state_[c] & 2u) return ground_[c];
    state_[c] |= 2u;
    const auto& gc = g_.cells[c];
    if (gc.is_ground) {
      const float z = zsurf(cell);
      ground_[c] = std::isnan(z) ? gc.zmin : z;
    } else if (std::isfinite(gc.zmin)) {
      ground_[c] = fit_ground(g_, cell, radius_, [this](int j) { return zsurf(j); }).second;
    }
    return ground_[c];
  }

 private:
  /// On first use: the cells' lowest voxels in input order (the running mean's order).
  void index() {
    const std::size_t n = g_.cells.size();
    zsurf_.assign(n, kNaN);
    ground_.assign(n, kNaN);
    state_.assign(n, 0);
    start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < pts_.size(); ++k)
      if (pts_[k].z() == g_.cells[static_cast<std::size_t>(cell_of_[k])].zmin)
        ++start_[static_cast<std::size_t>(cell_of_[k]) + 1];
    for (std::size_t c = 0; c < n; ++c) start_[c + 1] += start_[c];
    lowest_.resize(start_[n]);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < pts_.size(); ++k) {
      const auto c = static_cast<std::size_t>(cell_of_[k]);
      if (pts_[k].z() == g_.cells[c].zmin) lowest_[fill[c]++] = static_cast<std::uint32_t>(k);
    }
  }

  const Grid& g_;
  const std::vector<Eigen::Vector3f>& pts_;
  const std::vector<int>& cell_of_;
  const ReturnHeights* heights_;
  double radius_;
  std::vector<float> zsurf_, ground_;
  std::vector<std::uint8_t> state_;            ///< bit 0: zsurf_ known, bit 1: ground_ known
  std::vector<std::uint32_t> start_, lowest_;  ///< per cell: its lowest voxels (CSR)
};

/// Band voxels (step 2) with what every later step needs per voxel.
struct Band {
  std::vector<Eigen::Vector3f> pts;
  std::vector<float> height;  ///< above the local ground [m]
  std::vector<float> ground;  ///< local ground under it [m]
  std::vector<int> cell;      ///< ground-grid cell
};

enum class Reject { None, Size, Extent, Height, Fill, Tall, Shape, Under };

std::int64_t column_key(float x, float y, double v) {
  const auto ix = floor_int(x / v), iy = floor_int(y / v);
  return (ix << 32) ^ (iy & 0xffffffffLL);
}

/// Surface height of a column's top above the local ground, from the returns: the highest
/// return inside its top voxel (a side seen from below its top returns up to its edge; a top seen
/// from above, at its height) over the ground's surface height. No returns kept for that voxel:
/// its centre over the same ground.
float surface_height(const Column& c, float ground_surf, const ReturnHeights& heights) {
  const float top_z = c.ground + c.top;  // the top voxel's centre
  const float h = heights.highest(Eigen::Vector3f(float(c.xy.x()), float(c.xy.y()), top_z));
  return (std::isnan(h) ? top_z : h) - ground_surf;
}

/// Step 5 for one candidate: the box test (extent, height, fill, clearance), then body evidence.
Reject classify(const Band& band, std::span<const int> idx, const Grid& g,
                const DetectorConfig& cfg, const VoxelQuery& query, const ReturnHeights* heights,
                GroundSurface& surface, Detection& d) {
  if (static_cast<int>(idx.size()) < cfg.min_cluster_voxels) return Reject::Size;
  const auto& pts = band.pts;
  const double v = cfg.voxel;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : idx) mean += pts[i].cast<double>();
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i : idx) {
    const Eigen::Vector2d dd = pts[i].head<2>().cast<double>() - mean.head<2>();
    cov += dd * dd.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d major = es.eigenvectors().col(1), minor = es.eigenvectors().col(0);
  double hmax = -1e9;
  std::vector<double> as, bs;
  as.reserve(idx.size());
  bs.reserve(idx.size());
  for (int i : idx) {
    const Eigen::Vector2d dd = pts[i].head<2>().cast<double>() - mean.head<2>();
    as.push_back(dd.dot(major));
    bs.push_back(dd.dot(minor));
    hmax = std::max(hmax, double(band.height[i]));
  }
  // Extent between the trim_fraction and 1 - trim_fraction quantiles of the voxels along each
  // axis: a LiDAR's mixed returns at an edge (a beam footprint on both the object and what lies
  // behind it) leave a sparse fringe of single voxels beyond the object that min/max would count.
  // Height: top voxel centre above the ground voxel centre (~ the object's height, +-1 voxel).
  auto quantile = [](std::vector<double>& x, double q) {
    const auto k = static_cast<std::ptrdiff_t>(std::floor(q * double(x.size() - 1) + 0.5));
    std::nth_element(x.begin(), x.begin() + k, x.end());
    return x[static_cast<std::size_t>(k)];
  };
  const double t = cfg.trim_fraction;
  const double a0 = quantile(as, t), a1 = quantile(as, 1 - t), b0 = quantile(bs, t),
               b1 = quantile(bs, 1 - t);
  d.extent = {a1 - a0 + v, b1 - b0 + v, hmax};
  d.yaw = std::atan2(major.y(), major.x());
  d.position = mean;
  d.voxels = idx.size();
  if (d.extent.x() < cfg.length_min || d.extent.x() > cfg.length_max ||
      d.extent.y() < cfg.width_min || d.extent.y() > cfg.width_max)
    return Reject::Extent;
  if (d.extent.z() < cfg.height_min || d.extent.z() > cfg.height_max) return Reject::Height;
  // Columns and ground cells: only for what passed extent and height (most clusters do not).
  std::unordered_map<std::int64_t, Column> columns;
  std::unordered_map<std::int64_t, int> column_cell;  // ground cell of the column's first voxel
  std::set<int> cells;
  for (int i : idx) {
    auto [it, fresh] = columns.try_emplace(column_key(pts[i].x(), pts[i].y(), v));
    auto& c = it->second;
    if (fresh) {
      c.xy = {(std::floor(pts[i].x() / v) + 0.5) * v, (std::floor(pts[i].y() / v) + 0.5) * v};
      c.ground = band.ground[i];
      c.top = c.bottom = band.height[i];
      if (heights) column_cell[it->first] = band.cell[i];
    }
    c.top = std::max(c.top, band.height[i]);
    c.bottom = std::min(c.bottom, band.height[i]);
    cells.insert(band.cell[i]);
  }
  d.fill = double(columns.size()) * v * v / (d.extent.x() * d.extent.y());
  if (d.fill < cfg.min_fill) return Reject::Fill;
  std::size_t tall = 0;
  for (int c : cells) tall += g.cells[c].tall >= 2 ? 1 : 0;
  if (double(tall) > cfg.max_tall_fraction * double(cells.size())) return Reject::Tall;
  {  // measured always (the box test alone reports it too), decides only with shape_test
    std::vector<Column> cols;
    cols.reserve(columns.size());
    for (const auto& [key, col] : columns) {
      cols.push_back(col);
      if (heights)
        cols.back().surface = surface_height(col, surface.ground(column_cell[key]), *heights);
    }
    // Hash order must not decide anything: sort the columns by position.
    std::sort(cols.begin(), cols.end(), [](const Column& x, const Column& y) {
      return x.xy.x() != y.xy.x() ? x.xy.x() < y.xy.x() : x.xy.y() < y.xy.y();
    });
    d.shape = measure_body_shape(cols, major, cfg.shape, query);
    if (cfg.shape_test && d.shape.veto) return Reject::Under;
    if (cfg.shape_test && !d.shape.body) return Reject::Shape;
  }
  d.cells.clear();
  d.cells.reserve(idx.size());
  for (int i : idx) d.cells.push_back(pts[i]);
  return Reject::None;
}

/// Step 4's input, built once per cluster (its levels reuse it): the cluster's voxel columns in
/// first-seen order with their top height and their voxels (in cluster order), and a lookup from
/// column coordinates to column.
class ClusterColumns {
 public:
  ClusterColumns(const Band& band, std::span<const int> idx, double v) {
    std::vector<std::int64_t> kx(idx.size()), ky(idx.size());
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const auto& p = band.pts[static_cast<std::size_t>(idx[j])];
      kx[j] = floor_int(p.x() / v);
      ky[j] = floor_int(p.y() / v);
    }
    x0_ = *std::min_element(kx.begin(), kx.end()) - kReach;
    y0_ = *std::min_element(ky.begin(), ky.end()) - kReach;
    nx_ = *std::max_element(kx.begin(), kx.end()) + kReach + 1 - x0_;
    ny_ = *std::max_element(ky.begin(), ky.end()) + kReach + 1 - y0_;
    dense_ = nx_ <= kMaxDense / ny_;
    if (dense_) grid_.assign(static_cast<std::size_t>(nx_ * ny_), -1);
    std::vector<int> col(idx.size());
    for (std::size_t j = 0; j < idx.size(); ++j) {
      int c = at(kx[j], ky[j]);
      if (c < 0) {
        c = static_cast<int>(x_.size());
        x_.push_back(kx[j]);
        y_.push_back(ky[j]);
        top_.push_back(band.height[static_cast<std::size_t>(idx[j])]);
        if (dense_)
          grid_[static_cast<std::size_t>((ky[j] - y0_) * nx_ + (kx[j] - x0_))] = c;
        else
          map_[key(kx[j], ky[j])] = c;
      }
      auto& t = top_[static_cast<std::size_t>(c)];
      t = std::max(t, band.height[static_cast<std::size_t>(idx[j])]);
      col[j] = c;
    }
    start_.assign(x_.size() + 1, 0);
    for (const int c : col) ++start_[static_cast<std::size_t>(c) + 1];
    for (std::size_t c = 0; c < x_.size(); ++c) start_[c + 1] += start_[c];
    members_.resize(idx.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t j = 0; j < idx.size(); ++j)
      members_[fill[static_cast<std::size_t>(col[j])]++] = idx[j];
  }

  /// Highest column top [m].
  float top() const { return *std::max_element(top_.begin(), top_.end()); }
  /// Drop the columns whose top is above `level` (a taller object touching the body) and split
  /// what is left into connected column groups (neighbours up to kReach columns apart: the map of
  /// a low body seen from 0.3 m is sparse, and what touched it has just been cut away). Groups in
  /// the order of their first-seen column, grown breadth first; a column's voxels in cluster order.
  std::vector<std::vector<int>> peel(double level) const {
    const std::size_t n = x_.size();
    std::vector<int> group(n, -1);
    std::vector<int> queue;
    queue.reserve(n);
    std::vector<std::vector<int>> out;
    for (std::size_t seed = 0; seed < n; ++seed) {
      if (top_[seed] > level || group[seed] >= 0) continue;
      const int gi = static_cast<int>(out.size());
      out.emplace_back();
      queue.clear();
      queue.push_back(static_cast<int>(seed));
      group[seed] = gi;
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const auto k = static_cast<std::size_t>(queue[head]);
        out.back().insert(out.back().end(), members_.begin() + start_[k],
                          members_.begin() + start_[k + 1]);
        for (std::int64_t dy = -kReach; dy <= kReach; ++dy)
          for (std::int64_t dx = -kReach; dx <= kReach; ++dx) {
            const int nb = at(x_[k] + dx, y_[k] + dy);
            if (nb < 0) continue;
            const auto b = static_cast<std::size_t>(nb);
            if (top_[b] > level || group[b] >= 0) continue;
            group[b] = gi;
            queue.push_back(nb);
          }
      }
    }
    return out;
  }

  static constexpr std::int64_t kReach = 3;  ///< [columns] peeled pieces join this far apart

 private:
  static constexpr std::int64_t kMaxDense = 1 << 22;
  static std::int64_t key(std::int64_t x, std::int64_t y) { return (x << 32) ^ (y & 0xffffffffLL); }
  int at(std::int64_t x, std::int64_t y) const {
    if (dense_) return grid_[static_cast<std::size_t>((y - y0_) * nx_ + (x - x0_))];
    const auto it = map_.find(key(x, y));
    return it == map_.end() ? -1 : it->second;
  }

  std::vector<std::int64_t> x_, y_;  ///< column coordinates [voxels]
  std::vector<float> top_;           ///< highest voxel above the ground [m]
  std::vector<std::uint32_t> start_;
  std::vector<int> members_;                    ///< column c: members_[start_[c] .. start_[c + 1])
  std::int64_t x0_{0}, y0_{0}, nx_{0}, ny_{0};  ///< lookup box, kReach beyond the columns
  bool dense_{true};
  std::vector<int> grid_;                      ///< dense lookup: column or -1
  std::unordered_map<std::int64_t, int> map_;  ///< lookup when the box is too large
};

void count(DetectorResult& r, Reject why) {
  switch (why) {
    case Reject::Size:
      ++r.rejected_size;
      break;
    case Reject::Extent:
      ++r.rejected_extent;
      break;
    case Reject::Height:
      ++r.rejected_height;
      break;
    case Reject::Fill:
      ++r.rejected_fill;
      break;
    case Reject::Tall:
      ++r.rejected_tall;
      break;
    case Reject::Shape:
      ++r.rejected_shape;
      break;
    case Reject::Under:
      ++r.rejected_under;
      break;
    case Reject::None:
      break;
  }
}

}  // namespace

GroundTargetDetector::GroundTargetDetector(const DetectorConfig& cfg) : cfg_(cfg) {
  cfg_.shape.voxel = cfg_.voxel;
}

DetectorResult GroundTargetDetector::detect(const std::vector<Eigen::Vector3f>& occupied,
                                            const VoxelQuery& query,
                                            const ReturnHeights* heights) const {
  DetectorResult r;
  r.input_voxels = occupied.size();
  if (occupied.empty()) return r;

  // 1. Ground grid: lowest voxel per cell, grown from the floor, planes under objects.
  Eigen::Vector2f lo(std::numeric_limits<float>::max(), std::numeric_limits<float>::max()),
      hi = -lo;
  for (const auto& p : occupied) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  Grid g;
  g.cell = cfg_.cell;
  g.x0 = lo.x() - cfg_.cell;
  g.y0 = lo.y() - cfg_.cell;
  g.nx = static_cast<int>(std::ceil((hi.x() - g.x0) / cfg_.cell)) + 2;
  g.ny = static_cast<int>(std::ceil((hi.y() - g.y0) / cfg_.cell)) + 2;
  if (static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny) > kMaxCells) return r;
  g.cells.assign(static_cast<std::size_t>(g.nx) * g.ny, Cell{});
  std::vector<int> cell_of(occupied.size());
  for (std::size_t k = 0; k < occupied.size(); ++k) {
    const auto& p = occupied[k];
    cell_of[k] = g.index(p.x(), p.y());
    auto& c = g.cells[static_cast<std::size_t>(cell_of[k])];
    c.zmin = std::min(c.zmin, p.z());
  }
  r.ground_cells = grow_ground(g, cfg_);
  for (int i = 0; i < static_cast<int>(g.cells.size()); ++i) {
    auto& c = g.cells[i];
    if (c.is_ground)
      c.ground = c.zmin;
    else if (std::isfinite(c.zmin))  // the surface heights' plane is solved when asked for
      c.ground = fit_ground(g, i, cfg_.fit_radius, [](int) { return kNaN; }).first;
  }
  GroundSurface surface(g, occupied, cell_of, heights, cfg_.fit_radius);

  // 2. Height band above the local ground; voxels above it mark furniture-like cells.
  Band band;
  for (std::size_t k = 0; k < occupied.size(); ++k) {
    const auto& p = occupied[k];
    const int ci = cell_of[k];
    auto& c = g.cells[static_cast<std::size_t>(ci)];
    if (!std::isfinite(c.ground)) continue;
    const float h = p.z() - c.ground;
    if (h >= cfg_.band_min && h <= cfg_.band_max) {
      band.pts.push_back(p);
      band.height.push_back(h);
      band.ground.push_back(c.ground);
      band.cell.push_back(ci);
    } else if (h > cfg_.band_max && h <= cfg_.clearance_max) {
      ++c.tall;
    }
  }
  r.band_voxels = band.pts.size();
  if (band.pts.empty()) return r;

  // 3. Euclidean clustering: the clusters and order of PCL's extraction with its kd-tree
  //    (euclidean_clusters.hpp).
  EuclideanClusters clusters(cfg_.cluster_tolerance, cfg_.voxel);
  r.clusters = clusters.extract(band.pts);

  // 4-5. Shape test per cluster; a cluster too big, too high or under something tall is split
  // at height discontinuities, level by level, and its pieces tested.
  for (std::size_t ci = 0; ci < clusters.size(); ++ci) {
    const auto cl = clusters[ci];
    Detection d;
    const Reject why = classify(band, cl, g, cfg_, query, heights, surface, d);
    if (why == Reject::None) {
      r.detections.push_back(std::move(d));
      continue;
    }
    bool found = false;
    if (why == Reject::Extent || why == Reject::Height || why == Reject::Tall) {
      const ClusterColumns columns(band, cl, cfg_.voxel);
      const bool unpeeled_is_whole = cfg_.cluster_tolerance < ClusterColumns::kReach * cfg_.voxel;
      for (double level = cfg_.height_max; level >= cfg_.peel_min - 1e-9 && !found;
           level -= cfg_.voxel) {
        // Nothing above the level: one piece, the whole cluster (points closer than the
        // tolerance are fewer than kReach columns apart), skipped below anyway.
        if (unpeeled_is_whole && columns.top() <= level) continue;
        for (const auto& piece : columns.peel(level)) {
          if (piece.size() == cl.size()) continue;  // nothing peeled at this level
          Detection p;
          if (classify(band, piece, g, cfg_, query, heights, surface, p) != Reject::None) continue;
          p.split = true;
          r.detections.push_back(std::move(p));
          found = true;
        }
      }
    }
    if (found)
      ++r.split_clusters;
    else
      count(r, why);
  }
  return r;
}

}  // namespace peral::mapping
