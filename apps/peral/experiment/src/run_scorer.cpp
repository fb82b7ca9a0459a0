#include "peral/experiment/run_scorer.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <limits>

#include "peral/experiment/region.hpp"
#include "peral/experiment/run_result.hpp"
#include "peral/mapping/map_files.hpp"
#include "peral/metrics/atomic_file.hpp"

namespace peral::experiment {
namespace {

// The planned path: x, y of the run's reference.csv (what the planner published).
std::vector<Eigen::Vector2d> planned_path(const std::string& run_dir) {
  std::vector<Eigen::Vector2d> path;
  std::string text;
  if (!metrics::read_file(run_dir + "/reference.csv", text)) return path;
  const auto rows = parse_csv(text);
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].size() >= 3 && !rows[i][1].empty() && !rows[i][2].empty())
      path.emplace_back(std::strtod(rows[i][1].c_str(), nullptr),
                        std::strtod(rows[i][2].c_str(), nullptr));
  return path;
}

double ratio(std::size_t a, std::size_t b) {
  return b > 0 ? double(a) / double(b) : -1.0;
}

}  // namespace

std::vector<double> RunScorer::sweep_radii(std::size_t w) const {
  if (!spec_.roi_sweep.empty()) return spec_.roi_sweep;
  const auto& f = spec_.worlds[w].floor;
  const double room = f.size() == 4 ? std::hypot(f[1] - f[0], f[3] - f[2]) : 10.0;
  std::vector<double> d;
  for (double r : {0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0})
    if (r < room) d.push_back(r);
  d.push_back(room);
  return d;
}

const mapping::CompletenessEvaluator* RunScorer::evaluator(std::size_t world,
                                                           const std::string& file,
                                                           std::string* why) {
  if (auto it = evaluators_.find(world); it != evaluators_.end()) return it->second.get();
  auto pcd = mapping::read_pcd(file);
  if (!pcd.ok) {
    if (why) *why = pcd.error;
    return nullptr;
  }
  // Survey fields written by `peral world reference`: label (SurveyCategory), height above the
  // local floor. A plain PCD gets heights z - 0 and unknown labels.
  mapping::SurveyReference s;
  s.points = std::move(pcd.points);
  const auto& lab = pcd.extra["label"];
  const auto& h = pcd.extra["height"];
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const float l = i < lab.size() ? lab[i] : float(mapping::SurveyCategory::Unknown);
    s.category.push_back(l >= 0 && l < mapping::kSurveyCategories
                             ? mapping::SurveyCategory(int(l))
                             : mapping::SurveyCategory::Unknown);
    s.height.push_back(i < h.size() ? h[i] : s.points[i].z());
  }
  mapping::CompletenessConfig cfg;
  cfg.tolerance = spec_.reference.tolerance;
  auto ev = std::make_unique<mapping::CompletenessEvaluator>(std::move(s),
                                                             spec_.reference.resolution, cfg);
  return (evaluators_[world] = std::move(ev)).get();
}

bool RunScorer::score(const Job& job, const std::string& run_dir, const std::string& reference_file,
                      metrics::RunMetrics& m, std::string* why) {
  const auto* ev = evaluator(job.world, reference_file, why);
  if (!ev) return false;
  // 1. The robot's final map at its own resolution, scored against the survey.
  std::string err;
  // Debian's OctoMap is built with debug output ("Reading binary octree type OcTree" on stderr
  // for every read): kept out of the runner's progress lines, shown only if the read fails.
  std::ostringstream octomap_chatter;
  std::streambuf* const cerr_buf = std::cerr.rdbuf(octomap_chatter.rdbuf());
  auto tree = mapping::read_octree(run_dir + "/map.bt", &err);
  std::cerr.rdbuf(cerr_buf);
  if (!tree && !octomap_chatter.str().empty()) err += " (OctoMap: " + octomap_chatter.str() + ")";
  if (!tree) {
    if (why) *why = err;
    return false;
  }
  mapping::VoxelSet est;
  if (!mapping::VoxelSet::from_octree(*tree, tree->getResolution(), est, &err)) {
    if (why) *why = err;
    return false;
  }
  const auto r = ev->score(est);
  if (!r.ok) {
    if (why) *why = r.error;
    return false;
  }
  m.completeness = r.completeness;
  m.completeness_near_ground = r.completeness_near_ground;
  m.completeness_exact = r.completeness_exact;
  m.map_precision = r.precision;
  m.recall.clear();
  for (int c = 0; c < mapping::kSurveyCategories; ++c)
    if (r.reference_by_category[c] > 0)
      m.recall[mapping::to_string(mapping::SurveyCategory(c))] =
          ratio(r.matched_by_category[c], r.reference_by_category[c]);
  // 2. Region of interest and the sweep over D, per reference voxel column.
  const auto& world = spec_.worlds[job.world];
  const Region roi(world.roi, planned_path(run_dir), world.floor);
  const auto radii = sweep_radii(job.world);
  std::vector<std::size_t> ref_d(radii.size()), hit_d(radii.size()), ref_dn(radii.size()),
      hit_dn(radii.size());
  std::size_t ref_roi = 0, hit_roi = 0, ref_roin = 0, hit_roin = 0;
  const auto& keys = ev->reference().keys();
  for (std::size_t v = 0; v < keys.size(); ++v) {
    const auto c = ev->reference().centre(keys[v]);
    const bool seen = r.matched[v];
    const bool near = ev->voxel_near_ground(v);
    if (roi.usable() && roi.contains(c.x(), c.y())) {
      ++ref_roi, hit_roi += seen;
      ref_roin += near, hit_roin += near && seen;
    }
    const double d = roi.path_distance(c.x(), c.y());
    for (std::size_t i = 0; i < radii.size(); ++i)
      if (d <= radii[i]) ++ref_d[i], hit_d[i] += seen, ref_dn[i] += near, hit_dn[i] += near && seen;
  }
  m.completeness_roi = roi.usable() ? ratio(hit_roi, ref_roi) : -1.0;
  m.completeness_roi_near_ground = roi.usable() ? ratio(hit_roin, ref_roin) : -1.0;
  std::string csv = "radius_m,reference_voxels,completeness,completeness_near_ground\n";
  for (std::size_t i = 0; i < radii.size() && std::isfinite(roi.path_distance(0, 0)); ++i) {
    char b[128];
    std::snprintf(b, sizeof b, "%.3f,%zu,%.5f,%.5f\n", radii[i], ref_d[i],
                  ratio(hit_d[i], ref_d[i]), ratio(hit_dn[i], ref_dn[i]));
    csv += b;
  }
  return metrics::write_file_atomic(run_dir + "/roi_sweep.csv", csv, why);
}

}  // namespace peral::experiment
