#include "peral/mapping/body_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace peral::mapping {

namespace {

/// Nearest-rank percentile (q in [0, 1]) of a non-empty vector (reordered).
double percentile(std::vector<double>& v, double q) {
  const std::size_t k =
      std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * double(v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Lateral extent (across the axis) of some columns, with the columns at its two edges.
struct Extent {
  double b0{std::numeric_limits<double>::infinity()}, b1{-std::numeric_limits<double>::infinity()};
  const Column* lo{nullptr};
  const Column* hi{nullptr};
  void add(const Column& c, double b) {
    if (b < b0) b0 = b, lo = &c;
    if (b > b1) b1 = b, hi = &c;
  }
  bool empty() const { return lo == nullptr; }
  double width(double voxel) const { return b1 - b0 + voxel; }
};

struct Slice {
  std::vector<double> tops;
  Extent ext;
};

std::int64_t column_key(double x, double y, double v) {
  const auto ix = static_cast<std::int64_t>(std::floor(x / v)),
             iy = static_cast<std::int64_t>(std::floor(y / v));
  return (ix << 32) ^ (iy & 0xffffffffLL);
}

/// Does the map say where the object ends beside edge column `c`, going `dir` (unit, XY)? Some
/// column up to edge_search voxels beyond it (not the object's own) must hold an observed free
/// voxel at one of the heights the edge column occupies below its top voxel: a ray passed there,
/// so the object is not wider at that height. Not right beside it only: the mapper stops carving
/// carve_end_margin (0.1 m) short of a ray's endpoint, so the rays that hit a side leave the
/// voxels next to it unknown. Not the top layer: rays grazing over an object pass through the top
/// layer beside its highest voxels (the tangent of a roll seen from below its top; a single
/// mixed-return voxel behind it). Unknown all the way (occluded) or something occupied first
/// (an object touching it) leaves the width unmeasured.
bool bounded(const Column& c, const Eigen::Vector2d& dir,
             const std::unordered_set<std::int64_t>& own, const BodyShapeConfig& cfg,
             const VoxelQuery& query) {
  for (int k = 1; k <= cfg.edge_search; ++k) {
    const Eigen::Vector2d p = c.xy + dir * (k * cfg.voxel);
    if (own.count(column_key(p.x(), p.y(), cfg.voxel))) continue;
    bool occupied = false;
    for (double h = c.bottom; h <= c.top - 0.999 * cfg.voxel; h += cfg.voxel) {
      const auto st = query(Eigen::Vector3f(float(p.x()), float(p.y()), float(c.ground + h)));
      if (st == VoxelState::Free) return true;
      occupied |= st == VoxelState::Occupied;
    }
    if (occupied) return false;
  }
  return false;
}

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
  Extent end0, end1;  // the end segments (end_length from either end)
  std::vector<double> tops;
  tops.reserve(columns.size());
  for (const auto& c : columns) {
    const double a = c.xy.dot(axis), b = c.xy.dot(across);
    auto& sl = slices[std::min<std::size_t>(static_cast<std::size_t>((a - a0) / cfg.slice),
                                            slices.size() - 1)];
    sl.tops.push_back(c.height());
    sl.ext.add(c, b);
    if (a - a0 <= cfg.end_length) end0.add(c, b);
    if (a1 - a <= cfg.end_length) end1.add(c, b);
    tops.push_back(c.height());
  }
  // A width counts only where both of its edges are observed (see bounded()). Without a map to
  // ask (synthetic callers) every width counts.
  std::unordered_set<std::int64_t> own;
  const bool check = cfg.observed_widths && static_cast<bool>(query);
  if (check)
    for (const auto& c : columns) own.insert(column_key(c.xy.x(), c.xy.y(), cfg.voxel));
  auto observed = [&](const Extent& e) {
    return !check ||
           (bounded(*e.lo, -across, own, cfg, query) && bounded(*e.hi, across, own, cfg, query));
  };
  std::vector<double> heights;
  double wmax = 0;
  for (auto& sl : slices) {
    if (sl.tops.empty()) continue;
    ++s.slices;
    heights.push_back(percentile(sl.tops, 0.75));
    if (!observed(sl.ext)) continue;
    ++s.observed_slices;
    wmax = std::max(wmax, sl.ext.width(cfg.voxel));
  }

  // A. Height profile along the axis: head/torso above the legs.
  std::vector<double> hs = heights;
  const double hi = percentile(hs, 0.9), lo = percentile(hs, 0.1);
  s.contrast = hi > 0 ? (hi - lo) / hi : 0.0;
  s.profile_step = hi - lo;
  // B. Narrow end: the narrower observed end segment against the widest observed slice.
  for (const Extent* e : {&end0, &end1}) {
    if (e->empty() || wmax <= 0 || !observed(*e)) continue;
    s.end_observed = true;
    s.end_width_ratio = std::min(s.end_width_ratio, e->width(cfg.voxel) / wmax);
  }
  // C. Top level: share of columns within about half a voxel of the 90th-percentile top.
  const double top_level = percentile(tops, 0.9);
  std::size_t flat = 0;
  for (const auto& c : columns) flat += c.height() >= top_level - 0.6 * cfg.voxel ? 1 : 0;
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
  // The narrow end is necessary where it can be measured: at 5 cm voxels the height cues of a
  // 0.15-0.3 m object swing by one voxel with where its top falls in the grid; the head's width
  // does not. Where no end's width was observed (one side seen, the far side occluded), B says
  // nothing, and both height cues must hold.
  const bool enough = s.cue_count() >= cfg.min_cues;
  const bool a_and_c = (s.cues & 5u) == 5u;
  s.body =
      !s.veto && enough && (cfg.min_cues == 0 || (s.end_observed ? (s.cues & 2u) != 0 : a_and_c));
  return s;
}

}  // namespace peral::mapping
