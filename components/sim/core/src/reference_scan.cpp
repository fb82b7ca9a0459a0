#include "peral/sim/reference_scan.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

#include "peral/sim/ray_caster.hpp"
#include "peral/sim/rng.hpp"

namespace peral::sim {

ReferenceScanResult make_reference_scan(const World& world, const ReferenceScanConfig& cfg, std::uint64_t seed) {
  if (world.stations.empty()) throw std::runtime_error(world.source + ": no 'stations' listed for the reference scan");
  if (!(cfg.resolution > 0)) throw std::runtime_error("reference scan: resolution must be > 0");
  RayCaster caster(world.mesh);
  Rng rng(seed);
  const double step = (cfg.angular_step_deg > 0 ? cfg.angular_step_deg * M_PI / 180.0 : cfg.resolution / 20.0);
  const int n_az = static_cast<int>(std::ceil(2 * M_PI / step));
  const double el0 = cfg.elev_min_deg * M_PI / 180.0, el1 = cfg.elev_max_deg * M_PI / 180.0;
  const int n_el = static_cast<int>(std::ceil((el1 - el0) / step)) + 1;

  // Voxel accumulation by OctoMap key, so the voxels are exactly the map's.
  octomap::OcTree keyer(cfg.resolution);
  struct Acc {
    Eigen::Vector3d sum{Eigen::Vector3d::Zero()};
    int n{0};
  };
  std::unordered_map<octomap::OcTreeKey, Acc, octomap::OcTreeKey::KeyHash> vox;
  ReferenceScanResult res;
  res.resolution = cfg.resolution;
  res.stations = world.stations.size();
  std::vector<Ray> rays(static_cast<std::size_t>(n_el));
  std::vector<RayHit> hits(rays.size());
  for (const auto& st : world.stations) {
    for (int i = 0; i < n_az; ++i) {
      const double az = i * step;
      for (int j = 0; j < n_el; ++j) {
        const double el = std::min(el0 + j * step, el1);
        rays[j] = {st.cast<float>(), Eigen::Vector3f(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)),
                                                     float(std::sin(el)))};
      }
      caster.cast(rays, 0.05f, static_cast<float>(cfg.max_range), hits);
      res.rays += rays.size();
      for (std::size_t j = 0; j < rays.size(); ++j) {
        if (!hits[j].hit()) continue;
        const double r = hits[j].range + cfg.range_noise * rng.gauss();
        const Eigen::Vector3d p = st + r * rays[j].dir.cast<double>();
        octomap::OcTreeKey key;
        if (!keyer.coordToKeyChecked(p.x(), p.y(), p.z(), key)) continue;
        Acc& a = vox[key];
        a.sum += p;
        ++a.n;
        ++res.hits;
      }
    }
  }
  res.voxel_points.reserve(vox.size());
  for (const auto& [k, a] : vox) res.voxel_points.push_back((a.sum / a.n).cast<float>());
  // unordered_map order is implementation-defined: sort for reproducible files.
  std::sort(res.voxel_points.begin(), res.voxel_points.end(), [](const auto& a, const auto& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  });
  return res;
}

bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts, std::string* why) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    if (why) *why = "cannot write '" + path + "'";
    return false;
  }
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      << "WIDTH " << pts.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA binary\n";
  for (const auto& p : pts) out.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
  if (!out) {
    if (why) *why = "write failed for '" + path + "'";
    return false;
  }
  return true;
}

bool write_octomap_bt(const std::string& path, const std::vector<Eigen::Vector3f>& pts, double resolution,
                      std::string* why) {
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
