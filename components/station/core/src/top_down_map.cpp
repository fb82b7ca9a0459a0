#include "peral/station/top_down_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace peral::station {

TopDownGrid top_down(const octomap::OcTree& tree, const TopDownOptions& opt) {
  TopDownGrid g;
  double mnx = 1e300, mny = 1e300, mxx = -1e300, mxy = -1e300;
  struct P {
    double x, y, z;
  };
  std::vector<P> pts;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    double z = it.getZ();
    if (z < opt.z_floor || z > opt.z_ceiling) continue;
    pts.push_back({it.getX(), it.getY(), z});
    mnx = std::min(mnx, it.getX());
    mny = std::min(mny, it.getY());
    mxx = std::max(mxx, it.getX());
    mxy = std::max(mxy, it.getY());
  }
  g.occupied = pts.size();
  if (pts.empty()) return g;
  double res = tree.getResolution();
  // Coarsen until the grid fits max_cells.
  while (((mxx - mnx) / res + 1) * ((mxy - mny) / res + 1) > opt.max_cells) res *= 2;
  g.resolution = res;
  g.x0 = std::floor(mnx / res) * res;
  g.y0 = std::floor(mny / res) * res;
  g.width = static_cast<int>(std::floor((mxx - g.x0) / res)) + 1;
  g.height = static_cast<int>(std::floor((mxy - g.y0) / res)) + 1;
  g.z_min = opt.z_floor;
  g.z_max = opt.z_ceiling;
  std::vector<double> top(static_cast<std::size_t>(g.width) * g.height, -1e300);
  for (auto& p : pts) {
    int ix = std::clamp(static_cast<int>((p.x - g.x0) / res), 0, g.width - 1);
    int iy = std::clamp(static_cast<int>((p.y - g.y0) / res), 0, g.height - 1);
    auto& t = top[static_cast<std::size_t>(iy) * g.width + ix];
    t = std::max(t, p.z);
  }
  g.cells.resize(top.size(), 0);
  for (std::size_t i = 0; i < top.size(); ++i) {
    if (top[i] < -1e299) continue;
    double u = (top[i] - g.z_min) / (g.z_max - g.z_min);
    g.cells[i] = static_cast<std::uint8_t>(1 + std::lround(std::clamp(u, 0.0, 1.0) * 254));
  }
  return g;
}

TopDownGrid top_down_from_binary(const std::uint8_t* data, std::size_t size, double resolution,
                                 const TopDownOptions& opt) {
  if (!(resolution > 0) || !data || size == 0) return {};
  octomap::OcTree tree(resolution);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  if (!tree.readBinaryData(in)) return {};
  return top_down(tree, opt);
}

std::string base64(const std::vector<std::uint8_t>& b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((b.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < b.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint32_t>(b[i]) << 16;
    if (i + 1 < b.size()) v |= static_cast<std::uint32_t>(b[i + 1]) << 8;
    if (i + 2 < b.size()) v |= b[i + 2];
    o += k[(v >> 18) & 63];
    o += k[(v >> 12) & 63];
    o += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
    o += i + 2 < b.size() ? k[v & 63] : '=';
  }
  return o;
}

}  // namespace peral::station
