#include "peral/mapping/body_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::mapping {

namespace {

/// Nearest-rank percentile (q in [0, 1]) of a non-empty vector (reordered).
double percentile(std::vector<double>& v, double q) {
  const std::size_t k =
      std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * double(v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Slice {
  std::vector<double> tops;
  double b0{std::numeric_limits<double>::infinity()}, b1{-std::numeric_limits<double>::infinity()};
};

}  // namespace

BodyShape measure_body_shape(const std::vector<Column>& columns, const Eigen::Vector2d& axis,
                             const BodyShapeConfig& cfg, const VoxelQuery& query) {
  BodyShape s;
  if (columns.empty()) return s;
  const Eigen::Vector2d across(-axis.y(), axis.x());
  double a0 = std::numeric_limits<double>::infinity(), a1 = -a0;
  for (const auto& c : columns) {
    a0 = std::min(a0, c.xy.dot(axis));
    a1 = std::max(a1, c.xy.dot(axis));
  }
  // Slices along the axis: the height of a slice is the 75th percentile of its column tops (the
  // torso, not one noisy column; arms beside the torso are lower and must not pull it down).
  const int n = std::max(1, static_cast<int>(std::ceil((a1 - a0 + 1e-9) / cfg.slice)));
  std::vector<Slice> slices(static_cast<std::size_t>(n));
  double end0_b0 = 1e9, end0_b1 = -1e9, end1_b0 = 1e9, end1_b1 = -1e9;
  std::vector<double> tops;
  tops.reserve(columns.size());
  for (const auto& c : columns) {
    const double a = c.xy.dot(axis), b = c.xy.dot(across);
    auto& sl = slices[std::min<std::size_t>(static_cast<std::size_t>((a - a0) / cfg.slice),
                                            slices.size() - 1)];
    sl.tops.push_back(c.top);
    sl.b0 = std::min(sl.b0, b);
    sl.b1 = std::max(sl.b1, b);
    if (a - a0 <= cfg.end_length) end0_b0 = std::min(end0_b0, b), end0_b1 = std::max(end0_b1, b);
    if (a1 - a <= cfg.end_length) end1_b0 = std::min(end1_b0, b), end1_b1 = std::max(end1_b1, b);
    tops.push_back(c.top);
  }
  std::vector<double> heights, widths;
  for (auto& sl : slices) {
    if (sl.tops.empty()) continue;
    heights.push_back(percentile(sl.tops, 0.75));
    widths.push_back(sl.b1 - sl.b0 + cfg.voxel);
  }

  // A. Height profile along the axis: head/torso above the legs.
  std::vector<double> hs = heights;
  const double hi = percentile(hs, 0.9), lo = percentile(hs, 0.1);
  s.contrast = hi > 0 ? (hi - lo) / hi : 0.0;
  // B. Narrow end: the narrower end segment against the widest slice.
  const double wmax = *std::max_element(widths.begin(), widths.end());
  const double wend = std::min(end0_b1 - end0_b0, end1_b1 - end1_b0) + cfg.voxel;
  s.end_width_ratio = wmax > 0 ? wend / wmax : 1.0;
  // C. Top level: share of columns within about half a voxel of the 90th-percentile top.
  const double top_level = percentile(tops, 0.9);
  std::size_t flat = 0;
  for (const auto& c : columns) flat += c.top >= top_level - 0.6 * cfg.voxel ? 1 : 0;
  s.flat_top = double(flat) / double(columns.size());
  // Veto: raised columns with observed free space just under their lowest voxel.
  if (query) {
    std::size_t under = 0;
    for (const auto& c : columns) {
      if (c.bottom < cfg.raised_min) continue;
      const Eigen::Vector3f below(float(c.xy.x()), float(c.xy.y()),
                                  c.ground + c.bottom - float(cfg.voxel));
      under += query(below) == VoxelState::Free ? 1 : 0;
    }
    s.under_free = double(under) / double(columns.size());
  }
  s.cues = (s.contrast >= cfg.contrast_min ? 1u : 0u) |
           (s.end_width_ratio <= cfg.end_width_ratio_max ? 2u : 0u) |
           (s.flat_top <= cfg.flat_top_max ? 4u : 0u);
  s.veto = s.under_free > cfg.under_free_max;
  // The narrow end is necessary: at 5 cm voxels the height cues of a 0.15-0.3 m object swing
  // by one voxel with where its top falls in the grid; the head's width does not.
  s.body = !s.veto && s.cue_count() >= cfg.min_cues && (cfg.min_cues == 0 || (s.cues & 2u));
  return s;
}

}  // namespace peral::mapping
