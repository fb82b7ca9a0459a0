#include "peral/station/voxel_preview.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace peral::station {

VoxelPreviewResult voxel_preview(const std::vector<PreviewPoint>& in, double voxel,
                                 std::size_t max_points) {
  VoxelPreviewResult r;
  struct Acc {
    double x{0}, y{0}, z{0}, i{0};
    std::uint32_t n{0};
    std::size_t order{0};
  };
  std::unordered_map<std::uint64_t, Acc> cells;
  const double inv = voxel > 0 ? 1.0 / voxel : 1.0;
  for (auto& p : in) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++r.input;
    // 21 bits per axis: +-1e5 voxels, far beyond any LiDAR range at centimetre voxels.
    auto key = [&](float v) {
      return static_cast<std::uint64_t>(std::llround(std::floor(v * inv)) + (1 << 20)) & 0x1FFFFF;
    };
    std::uint64_t k = key(p.x) | key(p.y) << 21 | key(p.z) << 42;
    auto [it, fresh] = cells.try_emplace(k);
    if (fresh) it->second.order = cells.size();
    auto& a = it->second;
    a.x += p.x;
    a.y += p.y;
    a.z += p.z;
    a.i += p.intensity;
    ++a.n;
  }
  r.voxels = cells.size();
  std::vector<const Acc*> ordered(cells.size());
  for (auto& [k, a] : cells) ordered[a.order - 1] = &a;  // input order: deterministic output
  const double stride = max_points && ordered.size() > max_points
                            ? static_cast<double>(ordered.size()) / static_cast<double>(max_points)
                            : 1.0;
  for (double f = 0; f < static_cast<double>(ordered.size()) && r.points.size() < max_points;
       f += stride) {
    const Acc& a = *ordered[static_cast<std::size_t>(f)];
    r.points.push_back({static_cast<float>(a.x / a.n), static_cast<float>(a.y / a.n),
                        static_cast<float>(a.z / a.n), static_cast<float>(a.i / a.n)});
  }
  return r;
}

}  // namespace peral::station
