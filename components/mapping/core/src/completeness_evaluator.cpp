#include "peral/mapping/completeness_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace peral::mapping {

namespace {

// Points bucketed in cubic cells of edge `cell` (>= the query radius), so every point within the
// radius of a query lies in the 3x3x3 cells around it.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3f>& pts, double cell) : pts_(pts), cell_(cell) {
    entries_.reserve(pts.size());
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      std::uint64_t k;
      if (VoxelSet::key_of(cell_, pts[i].x(), pts[i].y(), pts[i].z(), k))
        entries_.push_back({k, i});
    }
    std::sort(entries_.begin(), entries_.end());
  }

  bool any_within(const Eigen::Vector3f& q, float radius) const {
    std::uint64_t centre;
    if (!VoxelSet::key_of(cell_, q.x(), q.y(), q.z(), centre)) return false;
    const auto c = VoxelSet::unpack(centre);
    const float r2 = radius * radius;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int kx = c[0] + dx, ky = c[1] + dy, kz = c[2] + dz;
          if (kx < 0 || ky < 0 || kz < 0 || kx > 0xFFFF || ky > 0xFFFF || kz > 0xFFFF) continue;
          const std::uint64_t k =
              (std::uint64_t(kx) << 32) | (std::uint64_t(ky) << 16) | std::uint64_t(kz);
          auto it = std::lower_bound(entries_.begin(), entries_.end(),
                                     std::pair<std::uint64_t, std::uint32_t>{k, 0});
          for (; it != entries_.end() && it->first == k; ++it)
            if ((pts_[it->second] - q).squaredNorm() <= r2) return true;
        }
    return false;
  }

 private:
  const std::vector<Eigen::Vector3f>& pts_;
  double cell_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries_;
};

bool same_resolution(double a, double b) {
  return std::abs(a - b) <= 1e-9 * b;
}

}  // namespace

const char* to_string(SurveyCategory c) {
  static const char* names[kSurveyCategories] = {"floor",      "wall",   "ceiling", "furniture",
                                                 "low_object", "target", "unknown"};
  const auto i = static_cast<std::size_t>(c);
  return i < kSurveyCategories ? names[i] : "unknown";
}

SurveyReference SurveyReference::from_voxels(const VoxelSet& v, double floor_height) {
  SurveyReference s;
  s.points = v.centres();
  s.category.assign(s.points.size(), SurveyCategory::Unknown);
  s.height.reserve(s.points.size());
  for (const auto& p : s.points) s.height.push_back(static_cast<float>(p.z() - floor_height));
  return s;
}

CompletenessEvaluator::CompletenessEvaluator(VoxelSet reference, CompletenessConfig cfg)
    : ref_(std::move(reference)), cfg_(cfg) {
  survey_ = SurveyReference::from_voxels(ref_, cfg_.floor_height);
  build_voxels(cfg_.floor_height);
}

CompletenessEvaluator::CompletenessEvaluator(SurveyReference survey, double resolution,
                                             CompletenessConfig cfg)
    : ref_(VoxelSet::from_points(survey.points, resolution)),
      cfg_(cfg),
      survey_(std::move(survey)) {
  survey_.category.resize(survey_.points.size(), SurveyCategory::Unknown);
  for (std::size_t i = survey_.height.size(); i < survey_.points.size(); ++i)
    survey_.height.push_back(static_cast<float>(survey_.points[i].z() - cfg_.floor_height));
  build_voxels(cfg_.floor_height);
}

// Each survey point's voxel; per voxel the mean point height and the most frequent label.
void CompletenessEvaluator::build_voxels(double floor_height) {
  ref_near_ = ref_.band(floor_height, floor_height + cfg_.near_ground_max);
  const auto& keys = ref_.keys();
  point_voxel_.assign(survey_.points.size(), UINT32_MAX);
  std::vector<double> hsum(keys.size(), 0.0);
  std::vector<std::uint32_t> n(keys.size(), 0);
  std::vector<std::array<std::uint32_t, kSurveyCategories>> votes(
      keys.size(), std::array<std::uint32_t, kSurveyCategories>{});
  for (std::size_t i = 0; i < survey_.points.size(); ++i) {
    const auto& p = survey_.points[i];
    std::uint64_t k;
    if (!VoxelSet::key_of(ref_.resolution(), p.x(), p.y(), p.z(), k)) continue;
    const auto it = std::lower_bound(keys.begin(), keys.end(), k);
    const auto v = static_cast<std::uint32_t>(it - keys.begin());
    point_voxel_[i] = v;
    hsum[v] += survey_.height[i];
    ++n[v];
    ++votes[v][std::min<std::size_t>(static_cast<std::size_t>(survey_.category[i]),
                                     kSurveyCategories - 1)];
  }
  voxel_height_.resize(keys.size());
  voxel_category_.resize(keys.size());
  for (std::size_t v = 0; v < keys.size(); ++v) {
    voxel_height_[v] = n[v] ? static_cast<float>(hsum[v] / n[v])
                            : static_cast<float>(ref_.centre(keys[v]).z() - floor_height);
    voxel_category_[v] = static_cast<SurveyCategory>(
        std::max_element(votes[v].begin(), votes[v].end()) - votes[v].begin());
  }
}

CompletenessResult CompletenessEvaluator::evaluate(const VoxelSet& est) const {
  CompletenessResult r;
  r.resolution = ref_.resolution();
  r.reference_voxels = ref_.size();
  r.reference_near_ground = ref_near_.size();
  r.estimate_voxels = est.size();
  if (!same_resolution(est.resolution(), ref_.resolution())) {
    r.error = "estimate resolution " + std::to_string(est.resolution()) +
              " m differs from reference resolution " + std::to_string(ref_.resolution()) + " m";
    return r;
  }
  r.matched_voxels = ref_.intersection_size(est);
  r.matched_near_ground = ref_near_.intersection_size(est);
  if (r.reference_voxels > 0)
    r.completeness = double(r.matched_voxels) / double(r.reference_voxels);
  if (r.reference_near_ground > 0)
    r.completeness_near_ground = double(r.matched_near_ground) / double(r.reference_near_ground);
  r.ok = true;
  return r;
}

CompletenessResult CompletenessEvaluator::evaluate(const octomap::OcTree& tree) const {
  VoxelSet est;
  std::string why;
  if (!VoxelSet::from_octree(tree, ref_.resolution(), est, &why)) {
    CompletenessResult r;
    r.resolution = ref_.resolution();
    r.reference_voxels = ref_.size();
    r.error = why;
    return r;
  }
  return evaluate(est);
}

CompletenessResult CompletenessEvaluator::score(const VoxelSet& est) const {
  CompletenessResult r;
  r.resolution = ref_.resolution();
  r.tolerance = cfg_.tolerance >= 0 ? cfg_.tolerance : ref_.resolution();
  r.reference_voxels = ref_.size();
  r.estimate_voxels = est.size();
  if (est.resolution() > ref_.resolution() * (1 + 1e-9)) {
    r.error = "estimate resolution " + std::to_string(est.resolution()) +
              " m is coarser than the reference's " + std::to_string(ref_.resolution()) + " m";
    return r;
  }
  const float tol = static_cast<float>(r.tolerance);
  const double cell = std::max(r.tolerance, 1e-3);
  // 1. Recall: a reference voxel is seen when any of its points has an estimated centre nearby.
  const auto est_pts = est.centres();
  const PointGrid est_grid(est_pts, cell);
  r.matched.assign(ref_.size(), false);
  for (std::size_t i = 0; i < survey_.points.size(); ++i) {
    const auto v = point_voxel_[i];
    if (v == UINT32_MAX || r.matched[v]) continue;
    if (est_grid.any_within(survey_.points[i], tol)) r.matched[v] = true;
  }
  // 2. Totals, near-ground band (height above the local floor) and categories.
  for (std::size_t v = 0; v < ref_.size(); ++v) {
    const bool near = voxel_near_ground(v);
    const auto c = static_cast<std::size_t>(voxel_category_[v]);
    r.matched_voxels += r.matched[v];
    r.reference_near_ground += near;
    r.matched_near_ground += near && r.matched[v];
    ++r.reference_by_category[c];
    r.matched_by_category[c] += r.matched[v];
  }
  if (r.reference_voxels > 0)
    r.completeness = double(r.matched_voxels) / double(r.reference_voxels);
  if (r.reference_near_ground > 0)
    r.completeness_near_ground = double(r.matched_near_ground) / double(r.reference_near_ground);
  // 3. Precision: estimated voxels near a survey point.
  const PointGrid ref_grid(survey_.points, cell);
  for (const auto& p : est_pts) r.precise_voxels += ref_grid.any_within(p, tol);
  if (!est_pts.empty()) r.precision = double(r.precise_voxels) / double(est_pts.size());
  // 4. The exact figure, for comparison with the paper's style of counting.
  if (r.reference_voxels > 0)
    r.completeness_exact =
        double(ref_.intersection_size(est.rekeyed(ref_.resolution()))) / double(r.reference_voxels);
  r.ok = true;
  return r;
}

}  // namespace peral::mapping
