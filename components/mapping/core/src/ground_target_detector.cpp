// The only translation unit of the mapping core that includes PCL (slow headers).
#include "peral/mapping/ground_target_detector.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>

namespace peral::mapping {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::size_t kMaxCells = 4'000'000;  // 400 m x 400 m at 0.2 m; larger inputs are refused

struct Cell {
  float zmin{std::numeric_limits<float>::infinity()};
  float ground{kNaN};  ///< local ground height, NaN = unknown
  bool is_ground{false};
  int tall{0};         ///< voxels between band_max and clearance_max
};

struct Grid {
  double x0{0}, y0{0}, cell{0.2};
  int nx{0}, ny{0};
  std::vector<Cell> cells;
  int index(float x, float y) const {
    const int ix = static_cast<int>(std::floor((x - x0) / cell)), iy = static_cast<int>(std::floor((y - y0) / cell));
    return (ix < 0 || iy < 0 || ix >= nx || iy >= ny) ? -1 : iy * nx + ix;
  }
  Eigen::Vector2d centre(int i) const { return {x0 + (i % nx + 0.5) * cell, y0 + (i / nx + 0.5) * cell}; }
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

/// Ground height under a non-ground cell: least-squares plane through ground cells nearby.
float fit_ground(const Grid& g, int i, double radius) {
  const Eigen::Vector2d c = g.centre(i);
  const int r = static_cast<int>(std::ceil(radius / g.cell));
  const int ix = i % g.nx, iy = i / g.nx;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int n = 0;
  double zsum = 0;
  for (int jy = std::max(0, iy - r); jy <= std::min(g.ny - 1, iy + r); ++jy)
    for (int jx = std::max(0, ix - r); jx <= std::min(g.nx - 1, ix + r); ++jx) {
      const auto& nb = g.cells[jy * g.nx + jx];
      if (!nb.is_ground) continue;
      const Eigen::Vector2d p = g.centre(jy * g.nx + jx) - c;
      if (p.norm() > radius) continue;
      const Eigen::Vector3d row(1.0, p.x(), p.y());
      A += row * row.transpose();
      b += row * nb.zmin;
      zsum += nb.zmin;
      ++n;
    }
  if (n == 0) return kNaN;
  if (n >= 6) {
    Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() == Eigen::Success && std::abs(ldlt.vectorD().minCoeff()) > 1e-6 * n) {
      const Eigen::Vector3d x = ldlt.solve(b);
      if (x.allFinite()) return static_cast<float>(x[0]);  // plane value at the cell centre
    }
  }
  return static_cast<float>(zsum / n);
}

}  // namespace

DetectorResult GroundTargetDetector::detect(const std::vector<Eigen::Vector3f>& occupied) const {
  DetectorResult r;
  r.input_voxels = occupied.size();
  if (occupied.empty()) return r;

  // 1. Ground grid: lowest voxel per cell, grown from the floor, planes under objects.
  Eigen::Vector2f lo(std::numeric_limits<float>::max(), std::numeric_limits<float>::max()), hi = -lo;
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
  r.ground_cells = grow_ground(g, cfg_);
  for (int i = 0; i < static_cast<int>(g.cells.size()); ++i) {
    auto& c = g.cells[i];
    if (c.is_ground) c.ground = c.zmin;
    else if (std::isfinite(c.zmin)) c.ground = fit_ground(g, i, cfg_.fit_radius);
  }

  // 2. Height band above the local ground; voxels above it mark furniture-like cells.
  auto band = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<float> heights;
  std::vector<int> band_cell;
  for (const auto& p : occupied) {
    const int ci = g.index(p.x(), p.y());
    auto& c = g.cells[ci];
    if (!std::isfinite(c.ground)) continue;
    const float h = p.z() - c.ground;
    if (h >= cfg_.band_min && h <= cfg_.band_max) {
      band->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      heights.push_back(h);
      band_cell.push_back(ci);
    } else if (h > cfg_.band_max && h <= cfg_.clearance_max) {
      ++c.tall;
    }
  }
  r.band_voxels = band->size();
  if (band->empty()) return r;

  // 3. Euclidean clustering.
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(band);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(cfg_.cluster_tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(band);
  ec.extract(clusters);
  r.clusters = clusters.size();

  // 4. Lying-person shape test per cluster.
  const double v = cfg_.voxel;
  for (const auto& cl : clusters) {
    const auto& idx = cl.indices;
    if (static_cast<int>(idx.size()) < cfg_.min_cluster_voxels) { ++r.rejected_size; continue; }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : idx) mean += band->points[i].getVector3fMap().cast<double>();
    mean /= static_cast<double>(idx.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (int i : idx) {
      const Eigen::Vector2d d = band->points[i].getVector3fMap().head<2>().cast<double>() - mean.head<2>();
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    const Eigen::Vector2d major = es.eigenvectors().col(1), minor = es.eigenvectors().col(0);
    double a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9, hmax = -1e9;
    std::set<std::pair<long, long>> columns;
    std::set<int> cells;
    for (int i : idx) {
      const Eigen::Vector2d d = band->points[i].getVector3fMap().head<2>().cast<double>() - mean.head<2>();
      const double a = d.dot(major), b = d.dot(minor);
      a0 = std::min(a0, a); a1 = std::max(a1, a);
      b0 = std::min(b0, b); b1 = std::max(b1, b);
      hmax = std::max(hmax, double(heights[i]));
      columns.emplace(std::lround(std::floor(band->points[i].x / v)), std::lround(std::floor(band->points[i].y / v)));
      cells.insert(band_cell[i]);
    }
    Detection d;
    // Height: top voxel centre above the ground voxel centre (~ the object's height, +-1 voxel).
    d.extent = {a1 - a0 + v, b1 - b0 + v, hmax};
    d.yaw = std::atan2(major.y(), major.x());
    d.position = mean;
    d.voxels = idx.size();
    d.fill = double(columns.size()) * v * v / (d.extent.x() * d.extent.y());
    if (d.extent.x() < cfg_.length_min || d.extent.x() > cfg_.length_max || d.extent.y() < cfg_.width_min ||
        d.extent.y() > cfg_.width_max) { ++r.rejected_extent; continue; }
    if (d.extent.z() < cfg_.height_min || d.extent.z() > cfg_.height_max) { ++r.rejected_height; continue; }
    if (d.fill < cfg_.min_fill) { ++r.rejected_fill; continue; }
    std::size_t tall = 0;
    for (int c : cells) tall += g.cells[c].tall >= 2 ? 1 : 0;
    if (double(tall) > cfg_.max_tall_fraction * double(cells.size())) { ++r.rejected_tall; continue; }
    r.detections.push_back(d);
  }
  return r;
}

}  // namespace peral::mapping
