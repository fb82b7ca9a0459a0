#include "peral/mapping/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>

#include "peral/mapping/voxel_set.hpp"

namespace peral::mapping {

namespace {

// Morton (Z-order) code of a key: sorting by it makes consecutive keys share tree ancestors.
std::uint64_t spread(std::uint64_t x) {
  x &= 0xffff;
  x = (x | x << 16) & 0x0000ff0000ffULL;
  x = (x | x << 8) & 0x00f00f00f00fULL;
  x = (x | x << 4) & 0x0c30c30c30c3ULL;
  x = (x | x << 2) & 0x249249249249ULL;
  return x;
}
std::uint64_t compact(std::uint64_t x) {
  x &= 0x249249249249ULL;
  x = (x ^ (x >> 2)) & 0x0c30c30c30c3ULL;
  x = (x ^ (x >> 4)) & 0x00f00f00f00fULL;
  x = (x ^ (x >> 8)) & 0x0000ff0000ffULL;
  x = (x ^ (x >> 16)) & 0xffffULL;
  return x;
}
std::uint64_t morton(const octomap::OcTreeKey& k) { return spread(k[0]) | spread(k[1]) << 1 | spread(k[2]) << 2; }
octomap::OcTreeKey unmorton(std::uint64_t m) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(compact(m)), static_cast<octomap::key_type>(compact(m >> 1)),
                            static_cast<octomap::key_type>(compact(m >> 2)));
}

// Leaf lookup for keys visited in Morton order: each lookup resumes from the deepest ancestor
// shared with the previous key instead of the root (OcTree::search semantics otherwise).
// Valid across lazy updateNode() calls: those only add children, never free ancestors.
class SortedLookup {
 public:
  explicit SortedLookup(const octomap::OcTree& t) : t_(t) {}
  const octomap::OcTreeNode* find(const octomap::OcTreeKey& k) {
    const auto* root = t_.getRoot();
    if (!root) return nullptr;
    int d = 0;
    if (root == path_[0]) {
      const unsigned diff = unsigned(k[0] ^ prev_[0]) | unsigned(k[1] ^ prev_[1]) | unsigned(k[2] ^ prev_[2]);
      const int shared = diff == 0 ? 16 : 15 - (31 - __builtin_clz(diff));
      d = std::min(shared, reached_);
    }
    path_[0] = root;
    prev_ = k;
    const octomap::OcTreeNode* node = path_[d];
    for (int i = d; i < 16; ++i) {
      const unsigned pos = octomap::computeChildIdx(k, 15 - i);
      if (!t_.nodeChildExists(node, pos)) {
        reached_ = i;
        return t_.nodeHasChildren(node) ? nullptr : node;  // pruned leaf covers k, or unknown
      }
      node = t_.getNodeChild(node, pos);
      path_[i + 1] = node;
    }
    reached_ = 16;
    return node;
  }

 private:
  const octomap::OcTree& t_;
  const octomap::OcTreeNode* path_[17]{};
  octomap::OcTreeKey prev_{0, 0, 0};
  int reached_{0};
};

void sort_unique(std::vector<std::uint64_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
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
  valid_.clear();
  const float max_r = static_cast<float>(cfg_.max_range), min_r = static_cast<float>(cfg_.min_range);
  const float carve_r = static_cast<float>(std::min(cfg_.carve_range, cfg_.max_range));
  const float margin = static_cast<float>(cfg_.carve_end_margin);

  // 1. Endpoints within range -> occupied keys; every finite point is a carving candidate.
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.allFinite()) { ++r.non_finite; continue; }
    const float range = (p - origin).norm();
    if (range < min_r) { ++r.too_close; continue; }
    valid_.push_back(i);
    if (range > max_r) { ++r.out_of_range; continue; }
    octomap::OcTreeKey k;
    if (tree_.coordToKeyChecked(p.x(), p.y(), p.z(), k)) occ_.push_back(morton(k));
    else ++r.out_of_range;
  }
  // 2. Free keys along an evenly spaced, per-frame rotating subset of the rays, each ray
  //    bounded by carve_range and stopped `margin` short of its endpoint.
  if (cfg_.carve && !valid_.empty()) {
    const std::size_t n = valid_.size();
    const std::size_t budget = cfg_.carve_rays > 0 ? static_cast<std::size_t>(cfg_.carve_rays) : n;
    const std::size_t step = (n + budget - 1) / budget;  // ceil: at most carve_rays rays
    const octomap::point3d o(origin.x(), origin.y(), origin.z());
    for (std::size_t j = frames_ % step; j < n; j += step) {
      const Eigen::Vector3f d = points[valid_[j]] - origin;
      const float range = d.norm();
      const float len = std::min(range - margin, carve_r);
      if (len <= cfg_.resolution) continue;
      const Eigen::Vector3f e = origin + d * (len / range);
      if (!tree_.computeRayKeys(o, octomap::point3d(e.x(), e.y(), e.z()), ray_)) continue;
      ++r.rays;
      for (const auto& k : ray_) free_.push_back(morton(k));
    }
  }
  // 3. Each distinct voxel once; a voxel hit in this frame is never also carved.
  sort_unique(occ_);
  sort_unique(free_);
  auto fe = std::set_difference(free_.begin(), free_.end(), occ_.begin(), occ_.end(), free_.begin());
  free_.erase(fe, free_.end());
  // 4. Skip leaves already clamped in the update's direction (most of them once the map is
  //    warm), found by the Morton-ordered lookup; update the rest lazily (finish() refreshes
  //    inner nodes).
  const float lmin = tree_.getClampingThresMinLog(), lmax = tree_.getClampingThresMaxLog();
  SortedLookup look(tree_);
  for (auto m : free_) {
    const auto k = unmorton(m);
    const auto* n = look.find(k);
    if (n && n->getLogOdds() <= lmin) { ++r.clamped_skips; continue; }
    tree_.updateNode(k, false, true);
  }
  SortedLookup look_occ(tree_);
  for (auto m : occ_) {
    const auto k = unmorton(m);
    const auto* n = look_occ.find(k);
    if (n && n->getLogOdds() >= lmax) { ++r.clamped_skips; continue; }
    tree_.updateNode(k, true, true);
  }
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
