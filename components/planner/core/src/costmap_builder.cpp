#include "peral/planner/costmap_builder.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "peral/util/octree_bytes.hpp"

namespace peral::planner {

std::unique_ptr<octomap::OcTree> CostmapBuilder::parse(const std::vector<unsigned char>& data,
                                                       double resolution, std::string* error) {
  if (data.empty()) {
    if (error) *error = "octomap message has no data";
    return nullptr;
  }
  const bool with_header =
      data.size() > 9 && std::string(data.begin(), data.begin() + 9) == "# Octomap";
  // Outside bytes: OctoMap's readers trust them (a garbage body crashes them); check first.
  const auto check = with_header ? util::check_octree_file(data.data(), data.size())
                                 : util::check_octree_binary_data(data.data(), data.size());
  if (!check.ok || (!with_header && resolution > 0.0 && !util::octree_resolution_ok(resolution))) {
    if (error)
      *error = "octomap data (" + std::to_string(data.size()) + " bytes) rejected: " +
               (check.ok ? "resolution " + std::to_string(resolution) + " m outside [1e-4, 1e3]"
                         : check.why);
    return nullptr;
  }
  auto tree = std::make_unique<octomap::OcTree>(resolution > 0.0 ? resolution : 0.05);
  std::stringstream ss(std::string(data.begin(), data.end()), std::ios::in | std::ios::binary);
  const bool ok = with_header ? tree->readBinary(ss) : static_cast<bool>(tree->readBinaryData(ss));
  if (!ok) {
    if (error)
      *error =
          "octomap data (" + std::to_string(data.size()) + " bytes) is not an OcTree binary stream";
    return nullptr;
  }
  return tree;
}

Costmap CostmapBuilder::build(const octomap::OcTree& tree, const CostmapConfig& cfg,
                              CostmapStats* stats) {
  const double tres = tree.getResolution();
  const double res = cfg.resolution > 0.0 ? cfg.resolution : tres;
  if (tree.size() == 0) return {};
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  const double ox = x0 - cfg.padding, oy = y0 - cfg.padding;
  const double cols = std::ceil((x1 - x0 + 2 * cfg.padding) / res),
               rows = std::ceil((y1 - y0 + 2 * cfg.padding) / res);
  auto reject = [&](const std::string& why) {
    if (stats) *stats = CostmapStats{}, stats->rejected = why;
    return Costmap{};
  };
  if (!(cols * rows <= cfg.max_cells))  // also NaN
    return reject("map spans " + std::to_string(x1 - x0) + " x " + std::to_string(y1 - y0) +
                  " m = " + std::to_string(cols) + " x " + std::to_string(rows) + " cells at " +
                  std::to_string(res) + " m, more than max_cells " + std::to_string(cfg.max_cells));
  // The loops below visit every tree-resolution voxel of occupied leafs and the xy footprint of
  // free ones near the floor: count them first (a pruned leaf of a hostile tree is huge).
  double visits = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs();
       it != end && visits <= cfg.max_voxel_visits; ++it) {
    const double n = std::max(1.0, std::round(it.getSize() / tres));
    visits += tree.isNodeOccupied(*it) ? n * n * n : n * n;
  }
  if (visits > cfg.max_voxel_visits)
    return reject("map leafs expand to more than max_voxel_visits " +
                  std::to_string(cfg.max_voxel_visits) + " voxels at " + std::to_string(tres) +
                  " m (pruned blocks too large)");
  Costmap map(ox, oy, static_cast<int>(cols), static_cast<int>(rows), res);
  const int w = map.width(), h = map.height();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> ground(static_cast<std::size_t>(w) * h, inf);
  std::vector<std::uint8_t> seen(ground.size(), 0);
  auto at = [w](int i, int j) { return static_cast<std::size_t>(j) * w + i; };

  // Visit every tree-resolution voxel of the occupied leafs (pruned leafs are expanded), and
  // the xy footprint of free leafs that reach into the robot's height band.
  auto for_occupied = [&](auto&& fn) {
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const double size = it.getSize();
      const int n = std::max(1, static_cast<int>(std::lround(size / tres)));
      const double base_x = it.getX() - 0.5 * size + 0.5 * tres,
                   base_y = it.getY() - 0.5 * size + 0.5 * tres,
                   base_z = it.getZ() - 0.5 * size + 0.5 * tres;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          int i, j;
          if (!map.to_index(base_x + a * tres, base_y + b * tres, i, j)) continue;
          for (int c = 0; c < n; ++c) fn(i, j, base_z + c * tres);
        }
    }
  };
  // 1. Ground height per cell.
  for_occupied([&](int i, int j, double z) {
    if (z <= cfg.max_ground_z) ground[at(i, j)] = std::min(ground[at(i, j)], static_cast<float>(z));
  });
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    if (it.getZ() - 0.5 * size > cfg.floor_z + cfg.robot_height ||
        it.getZ() + 0.5 * size < cfg.floor_z - 0.1)
      continue;
    const int n = std::max(1, static_cast<int>(std::lround(size / tres)));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        int i, j;
        if (map.to_index(it.getX() - 0.5 * size + (a + 0.5) * tres,
                         it.getY() - 0.5 * size + (b + 0.5) * tres, i, j))
          seen[at(i, j)] = 1;
      }
  }
  // 2. Obstacles in the robot's height band above the local ground.
  CostmapStats st;
  for_occupied([&](int i, int j, double z) {
    const float g = ground[at(i, j)];
    const double base = std::isfinite(g) ? g : cfg.floor_z;
    if (z > base + cfg.step_height && z <= base + cfg.robot_height)
      map.set(i, j, Costmap::Cell::Lethal);
  });
  // 3. Slope of a plane fitted to the ground heights in a (2k+1)^2 window.
  const int k = std::max(1, cfg.slope_window);
  const double max_grad = std::tan(cfg.max_slope_deg * std::numbers::pi / 180.0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (!std::isfinite(ground[at(i, j)])) continue;
      double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, sxy = 0, sxz = 0, syz = 0;
      for (int b = std::max(0, j - k); b <= std::min(h - 1, j + k); ++b)
        for (int a = std::max(0, i - k); a <= std::min(w - 1, i + k); ++a) {
          const float g = ground[at(a, b)];
          if (!std::isfinite(g)) continue;
          const double x = (a - i) * res, y = (b - j) * res;
          n += 1, sx += x, sy += y, sz += g, sxx += x * x, syy += y * y, sxy += x * y, sxz += x * g,
              syz += y * g;
        }
      if (n < 6) continue;
      // Centred normal equations for z = c + gx x + gy y.
      const double mx = sx / n, my = sy / n, mz = sz / n;
      const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
      const double cxz = sxz / n - mx * mz, cyz = syz / n - my * mz;
      const double det = cxx * cyy - cxy * cxy;
      if (det < 1e-12 * res * res * res * res) continue;
      const double gx = (cxz * cyy - cyz * cxy) / det, gy = (cyz * cxx - cxz * cxy) / det;
      if (std::hypot(gx, gy) > max_grad && map.cell(i, j) != Costmap::Cell::Lethal) {
        map.set(i, j, Costmap::Cell::Lethal);
        ++st.slope;
      }
    }
  // 4. Free where ground or free space near the floor was observed; the rest stays unknown.
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (map.cell(i, j) == Costmap::Cell::Lethal) {
        ++st.lethal;
      } else if (std::isfinite(ground[at(i, j)]) || seen[at(i, j)]) {
        map.set(i, j, Costmap::Cell::Free);
        ++st.free;
      } else {
        ++st.unknown;
      }
    }
  map.inflate(cfg.robot_radius, cfg.inflation_radius, cfg.cost_scale, cfg.unknown_cost,
              cfg.unknown_is_obstacle);
  if (stats) *stats = st;
  return map;
}

}  // namespace peral::planner
