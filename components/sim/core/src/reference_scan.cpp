#include "peral/sim/reference_scan.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "peral/sim/ray_caster.hpp"
#include "peral/sim/rng.hpp"

namespace peral::sim {

namespace {

// Labels (the PCD `label` field): sim::Category's values, which mapping::SurveyCategory mirrors,
// plus 6 = unknown.
constexpr std::uint8_t kUnknown = 6;
constexpr int kLabels = 7;
static_assert(static_cast<int>(Category::Target) == 5, "survey labels follow sim::Category");

// The world primitive's category (world schema: ramps are floor, low objects have tops <= 0.3 m);
// the numbers are mapping::SurveyCategory's.
std::uint8_t label_of(const RayHit& h) {
  return static_cast<std::uint8_t>(h.category);
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

bool is_ground(SurfaceKind k) {
  return k == SurfaceKind::Floor || k == SurfaceKind::Ramp;
}

// Grid stations over the floor, kept where a tripod fits: the floor (not a ramp or an object)
// is under the head and nothing is within the clearance around it at leg and head height.
std::vector<Eigen::Vector3d> grid_stations(const World& w, RayCaster& caster,
                                           const ReferenceScanConfig& cfg) {
  std::vector<Eigen::Vector3d> out;
  const auto& f = w.floor_extent;
  if (f.isEmpty()) return out;
  const double inset = 1.0;  // a surveyor keeps off the walls
  const double x0 = f.min().x() + inset, x1 = f.max().x() - inset, y0 = f.min().y() + inset,
               y1 = f.max().y() - inset;
  const double gx = std::max(1.0, std::ceil((x1 - x0) / cfg.station_spacing) + 1);
  const double gy = std::max(1.0, std::ceil((y1 - y0) / cfg.station_spacing) + 1);
  if (gx * gy > cfg.max_grid_stations)
    throw std::runtime_error(
        w.source + ": the reference scan's " + sci(cfg.station_spacing) +
        " m station grid over the floor (" + sci(f.sizes().x()) + " x " + sci(f.sizes().y()) +
        " m) has " + sci(gx * gy) + " places, over the budget max_grid_stations " +
        sci(cfg.max_grid_stations) + ": use a larger station spacing or a smaller world");
  const int nx = static_cast<int>(gx), ny = static_cast<int>(gy);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x = nx == 1 ? 0.5 * (x0 + x1) : x0 + (x1 - x0) * i / (nx - 1);
      const double y = ny == 1 ? 0.5 * (y0 + y1) : y0 + (y1 - y0) * j / (ny - 1);
      const Eigen::Vector3f head(float(x), float(y), float(cfg.tripod_height));
      const RayHit down = caster.cast_one({head, Eigen::Vector3f(0, 0, -1)});
      if (!down.hit() || down.kind != SurfaceKind::Floor || std::abs(head.z() - down.range) > 0.05)
        continue;
      bool clear = true;
      for (float z : {0.3f, float(cfg.tripod_height)})
        for (int a = 0; a < 8 && clear; ++a) {
          const Eigen::Vector3f dir(float(std::cos(a * M_PI / 4)), float(std::sin(a * M_PI / 4)),
                                    0.f);
          clear = !caster
                       .cast_one({Eigen::Vector3f(float(x), float(y), z), dir}, 0.f,
                                 float(cfg.station_clearance))
                       .hit();
        }
      if (clear) out.emplace_back(x, y, cfg.tripod_height);
    }
  return out;
}

double triangle_area(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  const Eigen::Vector3f a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
  return 0.5 * double((b - a).cross(c - a).norm());
}

double surface_area(const World& w) {
  double a = 0;
  for (std::size_t t = 0; t < w.mesh.size(); ++t) a += triangle_area(w.mesh, t);
  return a;
}

struct Acc {
  Eigen::Vector3d sum{Eigen::Vector3d::Zero()};
  std::uint32_t n{0};
  std::array<std::uint32_t, kLabels> votes{};
};

// Share of the world's surface area (area-weighted samples, one per ~(resolution/2)^2) that
// lies within one evaluation voxel of a survey point.
double surface_surveyed(const World& w, const std::vector<Eigen::Vector3f>& pts, double res,
                        Rng& rng) {
  octomap::OcTree keyer(res);
  std::unordered_set<octomap::OcTreeKey, octomap::OcTreeKey::KeyHash> seen;
  for (const auto& p : pts) {
    octomap::OcTreeKey k;
    if (keyer.coordToKeyChecked(p.x(), p.y(), p.z(), k)) seen.insert(k);
  }
  const double per = 4.0 / (res * res);  // samples per m^2
  std::size_t total = 0, covered = 0;
  for (std::size_t t = 0; t < w.mesh.size(); ++t) {
    const auto& tri = w.mesh.triangles[t];
    const Eigen::Vector3f a = w.mesh.vertices[tri[0]], b = w.mesh.vertices[tri[1]],
                          c = w.mesh.vertices[tri[2]];
    const double expect = triangle_area(w.mesh, t) * per;
    std::size_t n = static_cast<std::size_t>(expect);
    if (rng.uniform() < expect - static_cast<double>(n)) ++n;
    for (std::size_t s = 0; s < n; ++s) {
      double u = rng.uniform(), v = rng.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Eigen::Vector3f p = a + float(u) * (b - a) + float(v) * (c - a);
      octomap::OcTreeKey k;
      if (!keyer.coordToKeyChecked(p.x(), p.y(), p.z(), k)) continue;
      ++total;
      bool hit = false;
      for (int dx = -1; dx <= 1 && !hit; ++dx)
        for (int dy = -1; dy <= 1 && !hit; ++dy)
          for (int dz = -1; dz <= 1 && !hit; ++dz)
            hit = seen.count(octomap::OcTreeKey(static_cast<octomap::key_type>(k[0] + dx),
                                                static_cast<octomap::key_type>(k[1] + dy),
                                                static_cast<octomap::key_type>(k[2] + dz))) > 0;
      covered += hit;
    }
  }
  return total ? static_cast<double>(covered) / static_cast<double>(total) : -1.0;
}

// 1. Stations (the world's own, plus a grid over the free floor) and the angular steps; then,
// before a ray is cast, the scan's rays and an estimate of its survey points against the
// budget, saying what to change. Estimate: 2 points per point_resolution^2 of surface (a
// surface crosses more voxels than its area: tactical's reference at 0.1 holds 2,295,507 points
// for 1085 m^2 at 0.025 m, 1.3 per voxel area, having seen 88 % of it).
ReferenceScanPlan plan(const World& world, const ReferenceScanConfig& cfg, RayCaster& caster) {
  if (!(cfg.resolution > 0)) throw std::runtime_error("reference scan: resolution must be > 0");
  ReferenceScanPlan p;
  p.point_resolution = cfg.point_resolution > 0 ? cfg.point_resolution : cfg.resolution / 4;
  p.stations = world.stations;
  if (cfg.auto_stations)
    for (const auto& s : grid_stations(world, caster, cfg)) p.stations.push_back(s);
  if (p.stations.empty())
    throw std::runtime_error(
        world.source + ": no 'stations' listed and no free floor for a tripod (reference scan)");
  p.step =
      cfg.angular_step_deg > 0 ? cfg.angular_step_deg * M_PI / 180.0 : p.point_resolution / 8.0;
  p.n_az = static_cast<int>(std::ceil(2 * M_PI / p.step));
  const double el0 = cfg.elev_min_deg * M_PI / 180.0, el1 = cfg.elev_max_deg * M_PI / 180.0;
  p.n_el = static_cast<int>(std::ceil((el1 - el0) / p.step)) + 1;
  p.rays = double(p.stations.size()) * double(p.n_az) * double(p.n_el);
  p.surface_m2 = surface_area(world);
  p.survey_points_est = 2 * p.surface_m2 / (p.point_resolution * p.point_resolution);
  if (p.rays > cfg.max_rays)
    throw std::runtime_error(world.source + ": the reference scan would cast " + sci(p.rays) +
                             " rays from " + std::to_string(p.stations.size()) +
                             " stations, over the budget max_rays " + sci(cfg.max_rays) +
                             ": use a coarser resolution or angular step, fewer stations "
                             "(larger station spacing) or a smaller world");
  if (p.survey_points_est > cfg.max_survey_points)
    throw std::runtime_error(
        world.source + ": the reference scan would keep about " + sci(p.survey_points_est) +
        " survey points (" + sci(p.surface_m2) + " m^2 of surface at " + sci(p.point_resolution) +
        " m), over the budget max_survey_points " + sci(cfg.max_survey_points) +
        ": use a coarser resolution or a smaller world");
  return p;
}

}  // namespace

ReferenceScanPlan plan_reference_scan(const World& world, const ReferenceScanConfig& cfg) {
  RayCaster caster(world.mesh);
  return plan(world, cfg, caster);
}

ReferenceScanResult make_reference_scan(const World& world, const ReferenceScanConfig& cfg,
                                        std::uint64_t seed) {
  RayCaster caster(world.mesh);
  const ReferenceScanPlan pl = plan(world, cfg, caster);
  Rng rng(seed);
  ReferenceScanResult res;
  res.resolution = cfg.resolution;
  res.point_resolution = pl.point_resolution;
  res.stations = pl.stations;
  const double step = pl.step;
  const int n_az = pl.n_az, n_el = pl.n_el;
  const double el0 = cfg.elev_min_deg * M_PI / 180.0, el1 = cfg.elev_max_deg * M_PI / 180.0;
  const double threshold =
      0.1 / (cfg.range_at_10pct * cfg.range_at_10pct);  // rho cos / r^2 at the limit

  // 2. Scan: every detected return goes into its fine voxel (OctoMap keys, like the maps).
  octomap::OcTree keyer(res.point_resolution);
  std::unordered_map<octomap::OcTreeKey, Acc, octomap::OcTreeKey::KeyHash> vox;
  std::vector<Ray> rays(static_cast<std::size_t>(n_el));
  std::vector<RayHit> hits(rays.size());
  for (const auto& st : res.stations) {
    for (int i = 0; i < n_az; ++i) {
      const double az = i * step;
      for (int j = 0; j < n_el; ++j) {
        const double el = std::min(el0 + j * step, el1);
        rays[j] = {st.cast<float>(),
                   Eigen::Vector3f(float(std::cos(el) * std::cos(az)),
                                   float(std::cos(el) * std::sin(az)), float(std::sin(el)))};
      }
      caster.cast(rays, static_cast<float>(cfg.min_range), static_cast<float>(cfg.max_range), hits,
                  true);
      res.rays += rays.size();
      for (std::size_t j = 0; j < rays.size(); ++j) {
        const RayHit& h = hits[j];
        if (!h.hit()) continue;
        if (h.reflectivity * h.cos_incidence < threshold * h.range * h.range) {
          ++res.too_weak;
          continue;
        }
        const double r = h.range + cfg.range_noise * rng.gauss();
        const Eigen::Vector3d p = st + r * rays[j].dir.cast<double>();
        octomap::OcTreeKey key;
        if (!keyer.coordToKeyChecked(p.x(), p.y(), p.z(), key)) continue;
        Acc& a = vox[key];
        a.sum += p;
        ++a.n;
        ++a.votes[label_of(h)];
        ++res.hits;
      }
    }
  }
  // 3. Survey points (sorted: unordered_map order is implementation-defined), majority label.
  struct Pt {
    Eigen::Vector3f p;
    std::uint8_t label;
  };
  std::vector<Pt> pts;
  pts.reserve(vox.size());
  for (const auto& [k, a] : vox)
    pts.push_back({(a.sum / a.n).cast<float>(),
                   static_cast<std::uint8_t>(std::max_element(a.votes.begin(), a.votes.end()) -
                                             a.votes.begin())});
  std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) {
    return std::tie(a.p.x(), a.p.y(), a.p.z()) < std::tie(b.p.x(), b.p.y(), b.p.z());
  });
  // 4. Height above the local floor: straight down onto the floor or a ramp (0 where none is).
  RayCaster ground(world.mesh, is_ground);
  for (const auto& q : pts) {
    res.voxel_points.push_back(q.p);
    res.labels.push_back(q.label);
    const RayHit g =
        ground.cast_one({q.p + Eigen::Vector3f(0, 0, 0.02f), Eigen::Vector3f(0, 0, -1)});
    res.heights.push_back(g.hit() ? g.range - 0.02f : q.p.z());
  }
  if (cfg.surface_coverage)
    res.surface_surveyed = surface_surveyed(world, res.voxel_points, cfg.resolution, rng);
  return res;
}

bool write_survey_pcd(const std::string& path, const ReferenceScanResult& scan, std::string* why) {
  const auto n = scan.voxel_points.size();
  util::PcdWriteOptions opt;
  opt.comment =
      "peral survey reference: label = category (0 floor, 1 wall, 2 ceiling, 3 furniture, "
      "4 low object, 5 target, 6 unknown), height = m above the local floor";
  util::PcdField label{"label", {}}, height{"height", {}};
  label.values.reserve(n), height.values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    label.values.push_back(i < scan.labels.size() ? float(scan.labels[i]) : float(kUnknown));
    height.values.push_back(i < scan.heights.size() ? scan.heights[i] : scan.voxel_points[i].z());
  }
  opt.extra = {std::move(label), std::move(height)};
  return util::write_pcd(path, scan.voxel_points, opt, why);
}

bool write_octomap_bt(const std::string& path, const std::vector<Eigen::Vector3f>& pts,
                      double resolution, std::string* why) {
  octomap::OcTree tree(resolution);
  for (const auto& p : pts) tree.updateNode(octomap::point3d(p.x(), p.y(), p.z()), true, true);
  tree.updateInnerOccupancy();
  if (!tree.writeBinary(path)) {
    if (why) *why = "cannot write octomap '" + path + "'";
    return false;
  }
  return true;
}

}  // namespace peral::sim
