#include "peral/mapping/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>

#include "peral/mapping/voxel_set.hpp"

namespace peral::mapping {

namespace {

void sort_unique(std::vector<std::uint64_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

std::uint64_t bucket_of(const octomap::OcTreeKey& k, int s) {
  return (std::uint64_t(k[0] / s) << 32) | (std::uint64_t(k[1] / s) << 16) | std::uint64_t(k[2] / s);
}

}  // namespace

OccupancyMapper::OccupancyMapper(const MapperConfig& cfg) : cfg_(cfg), tree_(cfg.resolution) {
  tree_.setProbHit(cfg.prob_hit);
  tree_.setProbMiss(cfg.prob_miss);
  tree_.setClampingThresMin(cfg.clamp_min);
  tree_.setClampingThresMax(cfg.clamp_max);
}

InsertResult OccupancyMapper::insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin) {
  if (cfg_.plain) return insert_plain(points, origin);
  InsertResult r;
  r.points = points.size();
  if (!origin.allFinite()) {
    r.non_finite = points.size();
    return r;
  }
  occ_.clear();
  free_.clear();
  buckets_.clear();
  ray_ends_.clear();
  const int stride = std::max(1, static_cast<int>(std::lround(cfg_.carve_stride / cfg_.resolution)));
  const float max_r = static_cast<float>(cfg_.max_range), min_r = static_cast<float>(cfg_.min_range);
  const float margin = static_cast<float>(cfg_.carve_end_margin);

  // 1. Endpoints -> occupied keys; one carving ray per coarse bucket (bucket key, point index).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> firsts;
  firsts.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.allFinite()) { ++r.non_finite; continue; }
    const float range = (p - origin).norm();
    if (range < min_r) { ++r.too_close; continue; }
    Eigen::Vector3f end = p;
    if (range > max_r) {
      ++r.out_of_range;
      end = origin + (p - origin) * (max_r / range);
    }
    octomap::OcTreeKey k;
    if (!tree_.coordToKeyChecked(end.x(), end.y(), end.z(), k)) { ++r.out_of_range; continue; }
    if (range <= max_r) occ_.push_back(VoxelSet::pack(k));
    if (cfg_.carve) firsts.emplace_back(bucket_of(k, stride), i);
  }
  // 2. Free keys along the bucket rays, stopped `margin` short of the endpoint.
  std::sort(firsts.begin(), firsts.end());
  const octomap::point3d o(origin.x(), origin.y(), origin.z());
  for (std::size_t j = 0; j < firsts.size(); ++j) {
    if (j > 0 && firsts[j].first == firsts[j - 1].first) continue;
    const Eigen::Vector3f d = points[firsts[j].second] - origin;
    const float range = d.norm();
    const float len = std::min(range, max_r) - margin;
    if (len <= cfg_.resolution) continue;
    const Eigen::Vector3f e = origin + d * (len / range);
    if (!tree_.computeRayKeys(o, octomap::point3d(e.x(), e.y(), e.z()), ray_)) continue;
    ++r.rays;
    for (const auto& k : ray_) free_.push_back(VoxelSet::pack(k));
  }
  // 3. Each distinct voxel once; a voxel hit in this frame is never also carved.
  sort_unique(occ_);
  sort_unique(free_);
  auto fe = std::set_difference(free_.begin(), free_.end(), occ_.begin(), occ_.end(), free_.begin());
  free_.erase(fe, free_.end());
  // 4. Lazy updates: inner nodes are refreshed in finish() (updateNode aborts early on clamped leaves).
  for (auto k : free_) tree_.updateNode(VoxelSet::unpack(k), false, true);
  for (auto k : occ_) tree_.updateNode(VoxelSet::unpack(k), true, true);
  r.free_updates = free_.size();
  r.occupied_updates = occ_.size();
  r.inserted = true;
  ++frames_;
  dirty_ = true;
  return r;
}

InsertResult OccupancyMapper::insert_plain(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin) {
  InsertResult r;
  r.points = points.size();
  octomap::Pointcloud pc;
  pc.reserve(points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) { ++r.non_finite; continue; }
    if ((p - origin).norm() < cfg_.min_range) { ++r.too_close; continue; }
    pc.push_back(p.x(), p.y(), p.z());
  }
  tree_.insertPointCloud(pc, octomap::point3d(origin.x(), origin.y(), origin.z()), cfg_.max_range, false, false);
  r.rays = pc.size();
  r.inserted = true;
  ++frames_;
  return r;
}

void OccupancyMapper::finish() {
  if (!dirty_) return;
  tree_.updateInnerOccupancy();
  tree_.prune();
  dirty_ = false;
}

LeafCounts OccupancyMapper::count_leaves() const {
  LeafCounts c;
  for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
    if (tree_.isNodeOccupied(*it)) ++c.occupied;
    else ++c.free;
  }
  return c;
}

std::vector<Eigen::Vector3f> OccupancyMapper::occupied_centres() const {
  VoxelSet s;
  VoxelSet::from_octree(tree_, tree_.getResolution(), s, nullptr);
  return s.centres();
}

std::vector<Eigen::Vector3f> OccupancyMapper::occupied_centres(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const {
  std::vector<Eigen::Vector3f> out;
  const double res = tree_.getResolution();
  octomap::OcTreeKey klo, khi;
  if (!tree_.coordToKeyChecked(lo.x(), lo.y(), lo.z(), klo) || !tree_.coordToKeyChecked(hi.x(), hi.y(), hi.z(), khi))
    return occupied_centres();
  for (auto it = tree_.begin_leafs_bbx(klo, khi), end = tree_.end_leafs_bbx(); it != end; ++it) {
    if (!tree_.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const auto c = it.getCoordinate();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          out.emplace_back(c.x() - size / 2 + (i + 0.5) * res, c.y() - size / 2 + (j + 0.5) * res,
                           c.z() - size / 2 + (k + 0.5) * res);
  }
  return out;
}

}  // namespace peral::mapping
