#include "peral/mapping/see_through_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::mapping {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxVal = 32768.0;  // octomap tree_max_val: key = floor(coord / res) + 2^15
/// Face coordinates are widened by this before binning (rounding of the query's division).
constexpr double kFaceEps = 1e-6;
/// [m] taken off every bound: float bins, the walk's own rounding (~1e-12 voxel).
constexpr double kSafety = 1e-3;
// Face f = 2 * m + (negative side): the major axis m and the two others (u, v).
constexpr int kU[3] = {1, 0, 0}, kV[3] = {2, 2, 1};
}  // namespace

SeeThroughBound::SeeThroughBound(const Config& cfg)
    : cfg_(cfg), depth_(std::size_t{6} * std::size_t(cfg.bins) * std::size_t(cfg.bins), 0.0f) {}

void SeeThroughBound::splat(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  // Distance from R to the box itself; the directions, of the box grown by the slack.
  const Eigen::Vector3d l = lo - ref_, h = hi - ref_;
  const Eigen::Vector3d gap = (-h).cwiseMax(l).cwiseMax(0.0);
  const float d = static_cast<float>(gap.norm());
  const Eigen::Vector3d grow(cfg_.slack, cfg_.slack, cfg_.slack_z);
  const Eigen::Vector3d gl = l - grow, gh = h + grow;
  const int n = cfg_.bins;
  for (int m = 0; m < 3; ++m)
    for (int neg = 0; neg < 2; ++neg) {
      // x_m' = +-x_m > 0 on this face; its range over the grown box.
      const double m_lo = neg ? -gh[m] : gl[m], m_hi = neg ? -gl[m] : gh[m];
      if (m_hi <= 0) continue;
      int r0[2], r1[2];
      bool on_face = true;
      for (int k = 0; k < 2 && on_face; ++k) {
        const int a = k == 0 ? kU[m] : kV[m];
        const double la = gl[a], ha = gh[a];
        double c0, c1;  // extremes of x_a / x_m' over the box's part with x_m' > 0
        if (m_lo > 0) {
          c0 = la < 0 ? la / m_lo : la / m_hi;
          c1 = ha > 0 ? ha / m_lo : ha / m_hi;
        } else {
          c0 = la < 0 ? -kInf : la / m_hi;
          c1 = ha > 0 ? kInf : ha / m_hi;
        }
        c0 -= kFaceEps, c1 += kFaceEps;
        if (c0 > 1.0 || c1 < -1.0) on_face = false;
        r0[k] = bin(c0), r1[k] = bin(c1);
      }
      if (!on_face) continue;
      float* face = depth_.data() + std::size_t(2 * m + neg) * std::size_t(n) * std::size_t(n);
      for (int v = r0[1]; v <= r1[1]; ++v) {
        float* row = face + std::size_t(v) * std::size_t(n);
        for (int u = r0[0]; u <= r1[0]; ++u) row[u] = std::min(row[u], d);
      }
    }
}

void SeeThroughBound::rebuild(const OccupiedIndex& index, const Eigen::Vector3d& origin) {
  ref_ = origin;
  built_ = true;
  ++rebuilds_;
  std::fill(depth_.begin(), depth_.end(), std::numeric_limits<float>::infinity());
  const double res = cfg_.resolution, reach = cfg_.range + cfg_.slack + 14 * res;
  // Each block's occupied voxels as boxes of at most box_voxels^3 voxels: the box of the
  // occupied voxels of each part (block-local voxel ranges from the mask bits).
  const int n = std::clamp(cfg_.box_voxels, 1, 8), parts = (8 + n - 1) / n;
  index.for_each_block([&](std::uint32_t bx, std::uint32_t by, std::uint32_t bz,
                           const OccupiedIndex::Mask& mk) {
    for (int pz = 0; pz < parts; ++pz)
      for (int py = 0; py < parts; ++py)
        for (int px = 0; px < parts; ++px) {
          const int xa = px * n, xb = std::min(8, xa + n), ya = py * n, yb = std::min(8, ya + n);
          const std::uint64_t row = ((1ull << (xb - xa)) - 1) << xa;  // x bits of one y
          std::uint64_t sel = 0;
          for (int y = ya; y < yb; ++y) sel |= row << (8 * y);
          std::uint64_t any = 0;
          int z0 = 8, z1 = -1;
          for (int z = pz * n; z < std::min(8, pz * n + n); ++z)
            if (const std::uint64_t w = mk[std::size_t(z)] & sel)
              any |= w, z0 = std::min(z0, z), z1 = z;
          if (!any) continue;
          std::uint64_t cols = any;  // bit x of byte 0: some voxel with this x
          cols |= cols >> 32, cols |= cols >> 16, cols |= cols >> 8;
          const unsigned xs = static_cast<unsigned>(cols & 0xffu);
          unsigned ys = 0;
          for (int y = ya; y < yb; ++y)
            if ((any >> (8 * y)) & 0xffu) ys |= 1u << y;
          const int x0 = __builtin_ctz(xs), x1 = 31 - __builtin_clz(xs), y0 = __builtin_ctz(ys),
                    y1 = 31 - __builtin_clz(ys);
          const Eigen::Vector3d lo((double(bx * 8 + unsigned(x0)) - kMaxVal) * res,
                                   (double(by * 8 + unsigned(y0)) - kMaxVal) * res,
                                   (double(bz * 8 + unsigned(z0)) - kMaxVal) * res);
          const Eigen::Vector3d hi((double(bx * 8 + unsigned(x1) + 1) - kMaxVal) * res,
                                   (double(by * 8 + unsigned(y1) + 1) - kMaxVal) * res,
                                   (double(bz * 8 + unsigned(z1) + 1) - kMaxVal) * res);
          if (((lo - ref_).cwiseMax(ref_ - hi).cwiseMax(0.0)).norm() > reach) continue;
          splat(lo, hi);
        }
  });
}

void SeeThroughBound::add(const octomap::OcTreeKey& k) {
  const double res = cfg_.resolution;
  const Eigen::Vector3d lo((double(k[0]) - kMaxVal) * res, (double(k[1]) - kMaxVal) * res,
                           (double(k[2]) - kMaxVal) * res);
  splat(lo, lo.array() + res);
}

double SeeThroughBound::lower_bound(const Eigen::Vector3d& origin, const Eigen::Vector3d& u) const {
  const Eigen::Vector3d a = u.cwiseAbs();
  const int m = a[0] >= a[1] ? (a[0] >= a[2] ? 0 : 2) : (a[1] >= a[2] ? 1 : 2);
  if (!(a[m] > 0)) return 0.0;
  const int neg = u[m] < 0 ? 1 : 0;
  const int n = cfg_.bins;
  const int bu = bin(u[kU[m]] / a[m]), bv = bin(u[kV[m]] / a[m]);
  const double d =
      depth_[(std::size_t(2 * m + neg) * std::size_t(n) + std::size_t(bv)) * std::size_t(n) +
             std::size_t(bu)];
  if (!(d < kInf)) return cfg_.range * 2;  // nothing occupied in these directions
  const Eigen::Vector3d w = origin - ref_;
  const double w2 = w.squaredNorm();
  if (d * d <= w2) return 0.0;  // the voxel may be right at the sensor
  const double p = u.dot(w), q2 = std::max(0.0, w2 - p * p);
  return std::max(0.0, std::sqrt(d * d - q2) - p - kSafety);
}

}  // namespace peral::mapping
