#include "peral/mapping/see_through_walker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::mapping {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxVal = 32768.0;  // octomap tree_max_val: key = floor(coord / res) + 2^15
constexpr int B = 1 << OccupiedIndex::kShift;
/// Widening of a segment's voxel box [voxels]: far above the rounding of the walk's t values
/// (~1e-12 voxel), far below a voxel.
constexpr double kEps = 1e-6;
/// floor() of a coordinate in key space, where coordinates are >= 1 (checked per ray): the
/// truncation is the floor, and far cheaper than std::floor without SSE4.1.
int floor_pos(double x) {
  return static_cast<int>(x);
}

std::uint64_t pack(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return (std::uint64_t{x} << 32) | (std::uint64_t{y} << 16) | std::uint64_t{z};
}
}  // namespace

/// The ray in key space: u = coord / res + 2^15 (voxel = floor(u), block = floor(u / 8)),
/// p(t) = o + t d, t in [0, 1]; its endpoint voxel.
struct SeeThroughWalker::Ray {
  Eigen::Vector3d o, d;
  int step[3];
  double inv_d[3];
  std::uint32_t ex, ey, ez;
  double at(int a, double t) const { return o[a] + d[a] * t; }
};

// Could the segment p(t0..t1) of the ray cross an occupied voxel of block `c`? Tests the block's
// voxels inside the segment's box (widened by kEps): every voxel the single-voxel walk visits in
// the block over [t0, t1] lies in it, so no bit there means all of them are free (a ray over a
// floor block, above its floor voxels, costs this test instead of ~8 voxel steps).
bool SeeThroughWalker::crosses_occupied(const Ray& r, double t0, double t1, const int c[3],
                                        const OccupiedIndex::Mask& m) {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double p0 = r.at(a, t0) - c[a] * B, p1 = r.at(a, t1) - c[a] * B;
    // (Block-local: may be a rounding below 0, where truncation rounds up to 0: the box only
    // grows, and the voxels the walk visits are clamped into the block.)
    lo[a] = std::max(0, static_cast<int>(std::min(p0, p1) - kEps));
    hi[a] = std::min(B - 1, static_cast<int>(std::max(p0, p1) + kEps));
    if (lo[a] > hi[a]) return true;  // (rounding at a block face: walk it)
  }
  return OccupiedIndex::any_in(m, lo, hi);
}

void SeeThroughWalker::confirm() {
  for (const auto& c : run_)
    if (c.t <= t_limit_) out_->push_back(c.key);
  run_.clear();
}

// Single voxels of block `c` over [t, t_exit] (Amanatides-Woo), from the voxel the walk is in at
// t_in >= t (every voxel entered before t_in is free: the bound). The t at which the ray leaves
// voxel v on axis a is a function of v alone, so that state is computed, not walked. True when
// the endpoint voxel was reached: what precedes it without a gap is its surface, and the walk is
// over.
bool SeeThroughWalker::block_voxels(const Ray& r, double t, double t_in, double t_exit,
                                    const int c[3], const OccupiedIndex::Mask& m,
                                    std::size_t& steps) {
  int v[3];
  double t_max[3];
  auto leave = [&](int a, int va) {
    return r.step[a] == 0 ? kInf : ((va + (r.step[a] > 0 ? 1 : 0)) - r.o[a]) * r.inv_d[a];
  };
  for (int a = 0; a < 3; ++a) {
    const int lo = c[a] * B, hi = lo + B - 1;
    v[a] = std::clamp(floor_pos(r.at(a, t)), lo, hi);
    if (t_in > t && r.step[a] != 0) {
      const int last = r.step[a] > 0 ? hi : lo;
      while (v[a] != last && leave(a, v[a]) <= t_in) v[a] += r.step[a];
    }
    t_max[a] = leave(a, v[a]);
  }
  // The loop in scalars (an axis-indexed array would go through memory every step).
  int vx = v[0], vy = v[1], vz = v[2];
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const int sx = r.step[0], sy = r.step[1], sz = r.step[2];
  while (true) {
    ++steps;
    const auto x = static_cast<std::uint32_t>(vx), y = static_cast<std::uint32_t>(vy),
               z = static_cast<std::uint32_t>(vz);
    if (x == r.ex && y == r.ey && z == r.ez) {
      run_.clear();
      return true;
    }
    int a;
    double tm;  // where the ray leaves this voxel (ties: as axis() of the block walk)
    if (tx < ty)
      a = tx < tz ? 0 : 2, tm = tx < tz ? tx : tz;
    else
      a = ty < tz ? 1 : 2, tm = ty < tz ? ty : tz;
    if (OccupiedIndex::test(m, x, y, z))
      run_.push_back({pack(x, y, z), std::min(tm, t_exit)});
    else if (!run_.empty())
      confirm();  // free space behind the run: it was seen through
    if (tm >= t_exit) return false;
    if (a == 0) {
      vx += sx;
      if (vx < c[0] * B || vx >= (c[0] + 1) * B) return false;
      tx = leave(0, vx);
    } else if (a == 1) {
      vy += sy;
      if (vy < c[1] * B || vy >= (c[1] + 1) * B) return false;
      ty = leave(1, vy);
    } else {
      vz += sz;
      if (vz < c[2] * B || vz >= (c[2] + 1) * B) return false;
      tz = leave(2, vz);
    }
  }
}

std::size_t SeeThroughWalker::walk(const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                                   float margin, std::vector<std::uint64_t>& out, double from) {
  Ray r;
  r.o = origin.cast<double>() * inv_res_ + Eigen::Vector3d::Constant(kMaxVal);
  const Eigen::Vector3d e = end.cast<double>() * inv_res_ + Eigen::Vector3d::Constant(kMaxVal);
  r.d = e - r.o;
  const double len_vox = r.d.norm();
  if (!(len_vox > 0) || (r.o.array() < 1).any() || (r.o.array() > 65534).any() ||
      (e.array() < 1).any() || (e.array() > 65534).any())
    return 0;
  t_limit_ = 1.0 - margin * inv_res_ / len_vox;
  const double t_from = exhaustive_ ? 0.0 : from * inv_res_ / len_vox;
  if (t_from > t_limit_) return 0;  // every occupied voxel it enters is within the margin
  out_ = &out;
  run_.clear();
  r.ex = static_cast<std::uint32_t>(floor_pos(e.x()));
  r.ey = static_cast<std::uint32_t>(floor_pos(e.y()));
  r.ez = static_cast<std::uint32_t>(floor_pos(e.z()));
  const int ebx = static_cast<int>(r.ex) / B, eby = static_cast<int>(r.ey) / B,
            ebz = static_cast<int>(r.ez) / B;
  // Block walk (Amanatides-Woo over 8^3 blocks). The t at which the ray leaves block c on axis
  // a is a function of c alone (not accumulated), so the state the walk is in at any t can be
  // computed directly: that is how it starts at t_from.
  int c[3], c0[3];
  const int* step = r.step;
  double t_max[3];
  auto leave = [&](int a, int ca) {
    return step[a] == 0 ? kInf : ((ca + (step[a] > 0 ? 1 : 0)) * B - r.o[a]) * r.inv_d[a];
  };
  for (int a = 0; a < 3; ++a) {
    r.step[a] = r.d[a] > 0 ? 1 : r.d[a] < 0 ? -1 : 0;
    r.inv_d[a] = r.step[a] == 0 ? 0.0 : 1.0 / r.d[a];
  }
  for (int a = 0; a < 3; ++a) {
    c0[a] = c[a] = std::clamp(floor_pos(r.o[a] / B), 0, 65535 / B);
    t_max[a] = leave(a, c[a]);
  }
  double t = 0.0;
  if (t_from > 0) {
    // The walk from the origin is, at t_from, in the block whose faces crossed so far are
    // exactly those with leave() <= t_from on each axis; it entered it at the latest of them.
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      int ca = std::clamp(floor_pos(r.at(a, t_from) / B), 0, 65535 / B);
      ca = step[a] > 0 ? std::max(ca, c0[a]) : std::min(ca, c0[a]);
      while (leave(a, ca) <= t_from) ca += step[a];
      while (ca != c0[a] && leave(a, ca - step[a]) > t_from) ca -= step[a];
      c[a] = ca;
      t_max[a] = leave(a, ca);
      if (ca != c0[a]) t = std::max(t, leave(a, ca - step[a]));
    }
  }
  static const OccupiedIndex::Mask kEmpty{};
  std::size_t steps = 0;
  std::uint32_t chunk = ~0u, base = OccupiedIndex::kNone;
  while (true) {
    const int a =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const bool last = t_max[a] >= 1.0;
    const double t_exit = last ? 1.0 : t_max[a];
    ++blocks_;
    const auto bx = static_cast<std::uint32_t>(c[0]), by = static_cast<std::uint32_t>(c[1]),
               bz = static_cast<std::uint32_t>(c[2]);
    // Blocks are looked up in their 16^3-block chunk, found once per chunk the ray enters.
    const std::uint32_t id = OccupiedIndex::chunk_id(bx, by, bz);
    if (id != chunk) chunk = id, base = index_.chunk_base(id);
    const std::uint32_t b =
        base == OccupiedIndex::kNone ? OccupiedIndex::kNone : index_.block_in(base, bx, by, bz);
    const auto& m = b == OccupiedIndex::kNone ? kEmpty : index_.mask(b);
    const bool holds_end = c[0] == ebx && c[1] == eby && c[2] == ebz;
    const double t_in = std::max(t, t_from);  // (voxels entered before t_from are free)
    if (exhaustive_) {
      if (block_voxels(r, t, t_in, t_exit, c, m, steps)) return steps;
    } else if (!holds_end) {
      if (b == OccupiedIndex::kNone || !crosses_occupied(r, t_in, t_exit, c, m)) {
        if (!run_.empty()) confirm();  // every voxel the ray crosses in this block is free
      } else if (block_voxels(r, t, t_in, t_exit, c, m, steps)) {
        return steps;
      }
    } else if (last && t_in < t_limit_ &&
               (b == OccupiedIndex::kNone || !crosses_occupied(r, t_in, t_limit_, c, m))) {
      // The endpoint's block, nothing occupied in it before t_limit: no voxel of it can be
      // reported; a run from earlier blocks is confirmed by its first voxel (free) unless that
      // is the endpoint voxel (a run is never pending where the walk started at the bound).
      if (!run_.empty()) {
        bool first_is_end = true;
        const std::uint32_t ev[3] = {r.ex, r.ey, r.ez};
        for (int k = 0; k < 3; ++k)
          first_is_end =
              first_is_end && static_cast<std::uint32_t>(std::clamp(floor_pos(r.at(k, t)), c[k] * B,
                                                                    c[k] * B + B - 1)) == ev[k];
        if (!first_is_end) confirm();
      }
      run_.clear();
      return steps;
    } else if (block_voxels(r, t, t_in, t_exit, c, m, steps)) {
      return steps;
    }
    if (last) break;
    t = t_max[a];
    c[a] += step[a];
    t_max[a] = leave(a, c[a]);
  }
  run_.clear();  // never reached the endpoint voxel (rounding): report nothing unconfirmed
  return steps;
}

}  // namespace peral::mapping
