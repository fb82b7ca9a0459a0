#include "peral/mapping/ground_target_detector.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>
#include <span>
#include <tuple>
#include <unordered_map>

#include "peral/mapping/euclidean_clusters.hpp"

namespace peral::mapping {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::size_t kMaxCells = 4'000'000;  // 400 m x 400 m at 0.2 m; larger inputs are refused

struct Cell {
  float zmin{std::numeric_limits<float>::infinity()};  ///< centre of the lowest voxel [m]
  float ground{kNaN};  ///< local ground height (voxel centres), NaN = unknown
  /// Surface heights from the returns (ReturnHeights): mean return height in the lowest voxels
  /// (a floor scatters its returns about its height), and the local ground from those [m].
  float zsurf{kNaN}, ground_surf{kNaN};
  int zsurf_n{0};
  bool is_ground{false};
  int tall{0};  ///< voxels between band_max and clearance_max
};

struct Grid {
  double x0{0}, y0{0}, cell{0.2};
  int nx{0}, ny{0};
  std::vector<Cell> cells;
  int index(float x, float y) const {
    const int ix = static_cast<int>(std::floor((x - x0) / cell)),
              iy = static_cast<int>(std::floor((y - y0) / cell));
    return (ix < 0 || iy < 0 || ix >= nx || iy >= ny) ? -1 : iy * nx + ix;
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
/// their lowest voxel centres and (second value) of their surface heights.
std::pair<float, float> fit_ground(const Grid& g, int i, double radius) {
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
      const Eigen::Vector2d z(nb.zmin, std::isnan(nb.zsurf) ? nb.zmin : nb.zsurf);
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

/// Band voxels (step 2) with what every later step needs per voxel.
struct Band {
  std::vector<Eigen::Vector3f> pts;
  std::vector<float> height;       ///< above the local ground [m]
  std::vector<float> ground;       ///< local ground under it [m]
  std::vector<float> ground_surf;  ///< local ground from the returns' heights [m] (NaN: none)
  std::vector<int> cell;           ///< ground-grid cell
};

enum class Reject { None, Size, Extent, Height, Fill, Tall, Shape, Under };

std::int64_t column_key(float x, float y, double v) {
  const auto ix = static_cast<std::int64_t>(std::floor(x / v)),
             iy = static_cast<std::int64_t>(std::floor(y / v));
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
                Detection& d) {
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
  std::unordered_map<std::int64_t, Column> columns;
  std::unordered_map<std::int64_t, float> ground_surf;  // per column (only with `heights`)
  std::set<int> cells;
  for (int i : idx) {
    const Eigen::Vector2d dd = pts[i].head<2>().cast<double>() - mean.head<2>();
    as.push_back(dd.dot(major));
    bs.push_back(dd.dot(minor));
    hmax = std::max(hmax, double(band.height[i]));
    auto [it, fresh] = columns.try_emplace(column_key(pts[i].x(), pts[i].y(), v));
    auto& c = it->second;
    if (fresh) {
      c.xy = {(std::floor(pts[i].x() / v) + 0.5) * v, (std::floor(pts[i].y() / v) + 0.5) * v};
      c.ground = band.ground[i];
      c.top = c.bottom = band.height[i];
      if (heights) ground_surf[it->first] = band.ground_surf[i];
    }
    c.top = std::max(c.top, band.height[i]);
    c.bottom = std::min(c.bottom, band.height[i]);
    cells.insert(band.cell[i]);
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
  d.fill = double(columns.size()) * v * v / (d.extent.x() * d.extent.y());
  if (d.extent.x() < cfg.length_min || d.extent.x() > cfg.length_max ||
      d.extent.y() < cfg.width_min || d.extent.y() > cfg.width_max)
    return Reject::Extent;
  if (d.extent.z() < cfg.height_min || d.extent.z() > cfg.height_max) return Reject::Height;
  if (d.fill < cfg.min_fill) return Reject::Fill;
  std::size_t tall = 0;
  for (int c : cells) tall += g.cells[c].tall >= 2 ? 1 : 0;
  if (double(tall) > cfg.max_tall_fraction * double(cells.size())) return Reject::Tall;
  {  // measured always (the box test alone reports it too), decides only with shape_test
    std::vector<Column> cols;
    cols.reserve(columns.size());
    for (const auto& [key, col] : columns) {
      cols.push_back(col);
      if (heights) cols.back().surface = surface_height(col, ground_surf[key], *heights);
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

/// Step 4: drop the columns whose top is above `level` (a taller object touching the body) and
/// split what is left into connected column groups (neighbours up to 3 columns apart: the map of
/// a low body seen from 0.3 m is sparse, and what touched it has just been cut away).
std::vector<std::vector<int>> peel(const Band& band, std::span<const int> idx, double level,
                                   double v) {
  std::unordered_map<std::int64_t, float> top;
  for (int i : idx) {
    auto [it, fresh] =
        top.try_emplace(column_key(band.pts[i].x(), band.pts[i].y(), v), band.height[i]);
    if (!fresh) it->second = std::max(it->second, band.height[i]);
  }
  std::unordered_map<std::int64_t, std::vector<int>> kept;
  std::vector<std::int64_t> order;  // first-seen order keeps the result deterministic
  for (int i : idx) {
    const auto k = column_key(band.pts[i].x(), band.pts[i].y(), v);
    if (top[k] > level) continue;
    auto [it, fresh] = kept.try_emplace(k);
    if (fresh) order.push_back(k);
    it->second.push_back(i);
  }
  std::unordered_map<std::int64_t, int> group;
  std::vector<std::vector<int>> out;
  for (auto seed : order) {
    if (group.count(seed)) continue;
    const int gi = static_cast<int>(out.size());
    out.emplace_back();
    std::deque<std::int64_t> q{seed};
    group[seed] = gi;
    while (!q.empty()) {
      const auto k = q.front();
      q.pop_front();
      const auto& members = kept[k];
      out[gi].insert(out[gi].end(), members.begin(), members.end());
      const std::int64_t ix = k >> 32, iy = static_cast<std::int32_t>(k & 0xffffffffLL);
      for (std::int64_t dy = -3; dy <= 3; ++dy)
        for (std::int64_t dx = -3; dx <= 3; ++dx) {
          const std::int64_t nk = ((ix + dx) << 32) ^ ((iy + dy) & 0xffffffffLL);
          if (!kept.count(nk) || group.count(nk)) continue;
          group[nk] = gi;
          q.push_back(nk);
        }
    }
  }
  return out;
}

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
  for (const auto& p : occupied) {
    auto& c = g.cells[g.index(p.x(), p.y())];
    c.zmin = std::min(c.zmin, p.z());
  }
  if (heights)  // surface height of each cell's lowest voxels: the mean of their returns
    for (const auto& p : occupied) {
      auto& c = g.cells[g.index(p.x(), p.y())];
      if (p.z() != c.zmin) continue;
      const float m = heights->mean(p);
      if (std::isnan(m)) continue;
      c.zsurf = c.zsurf_n == 0 ? m : c.zsurf + (m - c.zsurf) / float(c.zsurf_n + 1);
      ++c.zsurf_n;
    }
  r.ground_cells = grow_ground(g, cfg_);
  for (int i = 0; i < static_cast<int>(g.cells.size()); ++i) {
    auto& c = g.cells[i];
    if (c.is_ground) {
      c.ground = c.zmin;
      c.ground_surf = std::isnan(c.zsurf) ? c.zmin : c.zsurf;
    } else if (std::isfinite(c.zmin)) {
      std::tie(c.ground, c.ground_surf) = fit_ground(g, i, cfg_.fit_radius);
    }
  }

  // 2. Height band above the local ground; voxels above it mark furniture-like cells.
  Band band;
  for (const auto& p : occupied) {
    const int ci = g.index(p.x(), p.y());
    auto& c = g.cells[ci];
    if (!std::isfinite(c.ground)) continue;
    const float h = p.z() - c.ground;
    if (h >= cfg_.band_min && h <= cfg_.band_max) {
      band.pts.push_back(p);
      band.height.push_back(h);
      band.ground.push_back(c.ground);
      band.ground_surf.push_back(c.ground_surf);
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
    const Reject why = classify(band, cl, g, cfg_, query, heights, d);
    if (why == Reject::None) {
      r.detections.push_back(std::move(d));
      continue;
    }
    bool found = false;
    if (why == Reject::Extent || why == Reject::Height || why == Reject::Tall) {
      for (double level = cfg_.height_max; level >= cfg_.peel_min - 1e-9 && !found;
           level -= cfg_.voxel) {
        for (const auto& piece : peel(band, cl, level, cfg_.voxel)) {
          if (piece.size() == cl.size()) continue;  // nothing peeled at this level
          Detection p;
          if (classify(band, piece, g, cfg_, query, heights, p) != Reject::None) continue;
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
