#include "peral/mapping/see_through_walker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::mapping {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxVal = 32768.0;  // octomap tree_max_val: key = floor(coord / res) + 2^15

// Amanatides-Woo set-up for cells of size `cell` along p(t) = o + t d, t in [t0, 1].
struct Dda {
  int c[3], step[3];
  double t_max[3], t_delta[3];
  Dda(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double cell, const int lo[3],
      const int hi[3]) {
    for (int a = 0; a < 3; ++a) {
      const double p = o[a] + d[a] * t0;
      c[a] = std::clamp(static_cast<int>(std::floor(p / cell)), lo[a], hi[a]);
      if (d[a] > 0) {
        step[a] = 1;
        t_max[a] = ((c[a] + 1) * cell - o[a]) / d[a];
        t_delta[a] = cell / d[a];
      } else if (d[a] < 0) {
        step[a] = -1;
        t_max[a] = (c[a] * cell - o[a]) / d[a];
        t_delta[a] = -cell / d[a];
      } else {
        step[a] = 0;
        t_max[a] = kInf;
        t_delta[a] = kInf;
      }
    }
  }
  int axis() const {
    return t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
  }
};

std::uint64_t pack(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return (std::uint64_t{x} << 32) | (std::uint64_t{y} << 16) | std::uint64_t{z};
}
}  // namespace

// Could the segment p(t0..t1) of the ray cross an occupied voxel of block `c`? Tests the block's
// voxels inside the segment's bounding box, widened by a voxel against rounding: no bit there
// means every voxel the ray crosses in the block is free (a ray over a floor block, above its
// floor voxels, costs this test instead of ~8 voxel steps).
bool SeeThroughWalker::crosses_occupied(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                        double t0, double t1, const int c[3],
                                        std::uint32_t block) const {
  constexpr int B = 1 << OccupiedIndex::kShift;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double p0 = o[a] + d[a] * t0 - c[a] * B, p1 = o[a] + d[a] * t1 - c[a] * B;
    lo[a] = std::max(0, static_cast<int>(std::floor(std::min(p0, p1))) - 1);
    hi[a] = std::min(B - 1, static_cast<int>(std::floor(std::max(p0, p1))) + 1);
    if (lo[a] > hi[a]) return true;  // (rounding at a block face: walk it)
  }
  return OccupiedIndex::any_in(index_.mask(block), lo, hi);
}

void SeeThroughWalker::confirm() {
  for (const auto& c : run_)
    if (c.t <= t_limit_) out_->push_back(c.key);
  run_.clear();
}

void SeeThroughWalker::voxel(std::uint32_t x, std::uint32_t y, std::uint32_t z, bool occupied,
                             double t_out) {
  if (occupied)
    run_.push_back({pack(x, y, z), t_out});
  else if (!run_.empty())
    confirm();  // free space behind the run: it was seen through
}

std::size_t SeeThroughWalker::walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                                   float margin, std::vector<std::uint64_t>& out) {
  // Key space: u = coord / res + 2^15, voxel = floor(u), block = floor(u / 8).
  const Eigen::Vector3d o = origin.cast<double>() * inv_res_ + Eigen::Vector3d::Constant(kMaxVal);
  const Eigen::Vector3d e = end.cast<double>() * inv_res_ + Eigen::Vector3d::Constant(kMaxVal);
  const Eigen::Vector3d d = e - o;
  const double len_vox = d.norm();
  if (!(len_vox > 0) || (o.array() < 1).any() || (o.array() > 65534).any() ||
      (e.array() < 1).any() || (e.array() > 65534).any())
    return 0;
  out_ = &out;
  run_.clear();
  t_limit_ = 1.0 - margin * inv_res_ / len_vox;
  const std::uint32_t ex = static_cast<std::uint32_t>(std::floor(e.x())),
                      ey = static_cast<std::uint32_t>(std::floor(e.y())),
                      ez = static_cast<std::uint32_t>(std::floor(e.z()));
  constexpr int B = 1 << OccupiedIndex::kShift;
  const int blo[3] = {0, 0, 0}, bhi[3] = {65535 / B, 65535 / B, 65535 / B};
  Dda blk(o, d, 0.0, B, blo, bhi);
  std::size_t steps = 0;
  double t = 0.0;
  while (true) {
    const int a = blk.axis();
    const double t_exit = std::min(blk.t_max[a], 1.0);
    ++blocks_;
    const std::uint32_t b = index_.find(blk.c[0], blk.c[1], blk.c[2]);
    const bool holds_end =
        int(ex) / B == blk.c[0] && int(ey) / B == blk.c[1] && int(ez) / B == blk.c[2];
    if (!holds_end && (b == OccupiedIndex::kNone || !crosses_occupied(o, d, t, t_exit, blk.c, b))) {
      if (!run_.empty()) confirm();  // every voxel the ray crosses in this block is free
    } else {
      // Single voxels inside this block, over [t, t_exit].
      const int vlo[3] = {blk.c[0] * B, blk.c[1] * B, blk.c[2] * B};
      const int vhi[3] = {vlo[0] + B - 1, vlo[1] + B - 1, vlo[2] + B - 1};
      static const OccupiedIndex::Mask kEmpty{};
      const auto& m = b == OccupiedIndex::kNone ? kEmpty : index_.mask(b);
      Dda v(o, d, t, 1.0, vlo, vhi);
      while (true) {
        const int va = v.axis();
        const double tv = std::min(v.t_max[va], t_exit);
        const std::uint32_t x = v.c[0], y = v.c[1], z = v.c[2];
        const bool at_end = x == ex && y == ey && z == ez;
        ++steps;
        if (at_end) {  // the endpoint voxel: what precedes it without a gap is its surface
          run_.clear();
          return steps;
        }
        voxel(x, y, z, OccupiedIndex::test(m, x, y, z), tv);
        if (v.t_max[va] >= t_exit) break;
        v.c[va] += v.step[va];
        if (v.c[va] < vlo[va] || v.c[va] > vhi[va]) break;
        v.t_max[va] += v.t_delta[va];
      }
    }
    if (blk.t_max[a] >= 1.0) break;
    t = blk.t_max[a];
    blk.c[a] += blk.step[a];
    blk.t_max[a] += blk.t_delta[a];
  }
  run_.clear();  // never reached the endpoint voxel (rounding): report nothing unconfirmed
  return steps;
}

}  // namespace peral::mapping
