#include "peral/lidar_ingest/cloud_filter.hpp"

#include <algorithm>
#include <cmath>

namespace peral::lidar_ingest {

CloudFilter::CloudFilter(CloudFilterConfig cfg) : cfg_(std::move(cfg)) {}

CloudFilterStats CloudFilter::apply(const std::vector<RawPoint>& in, std::vector<RawPoint>& out) {
  CloudFilterStats st;
  out.clear();
  out.reserve(in.size());
  st.in = in.size();
  const double blind2 = cfg_.blind * cfg_.blind, max2 = cfg_.max_range * cfg_.max_range;
  const double r2 = cfg_.self_sphere_radius * cfg_.self_sphere_radius;
  float last_t = -1e30f;
  for (const auto& p : in) {
    // 1. Invalid values (NaN/inf, the all-zero "no return" point).
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++st.nonfinite;
      continue;
    }
    if (p.x == 0.f && p.y == 0.f && p.z == 0.f) {
      ++st.zero;
      continue;
    }
    // 2. Time offset must be finite and inside the frame.
    if (!std::isfinite(p.t) || p.t < 0.f || p.t > cfg_.max_time_span) {
      ++st.bad_time;
      continue;
    }
    // 3. Range: blind zone and far crop.
    const double d2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (d2 < blind2) {
      ++st.blind;
      continue;
    }
    if (d2 > max2) {
      ++st.range;
      continue;
    }
    // 4. The robot itself: shell sphere and mast box in the LiDAR frame.
    if (cfg_.self_sphere) {
      const double dx = p.x - cfg_.self_sphere_centre[0], dy = p.y - cfg_.self_sphere_centre[1],
                   dz = p.z - cfg_.self_sphere_centre[2];
      if (dx * dx + dy * dy + dz * dz < r2) {
        ++st.self;
        continue;
      }
    }
    if (cfg_.self_box && p.x >= cfg_.self_box_min[0] && p.x <= cfg_.self_box_max[0] &&
        p.y >= cfg_.self_box_min[1] && p.y <= cfg_.self_box_max[1] && p.z >= cfg_.self_box_min[2] &&
        p.z <= cfg_.self_box_max[2]) {
      ++st.self;
      continue;
    }
    if (p.t < last_t) ++st.nonmonotonic;
    last_t = p.t;
    out.push_back(p);
  }
  // 5. Time order: odometry deskews per point and expects increasing t.
  if (st.nonmonotonic > 0) {
    if (cfg_.reject_nonmonotonic) {
      st.rejected = true;
      st.why = "time offsets not monotonic (" + std::to_string(st.nonmonotonic) + " inversions)";
      out.clear();
      return st;
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const RawPoint& a, const RawPoint& b) { return a.t < b.t; });
    st.sorted = true;
  }
  // 6. Optional downsampling (keeps time order).
  const std::size_t before = out.size();
  if (cfg_.downsample == "skip" && cfg_.skip > 1) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < out.size(); i += static_cast<std::size_t>(cfg_.skip))
      out[w++] = out[i];
    out.resize(w);
  } else if (cfg_.downsample == "voxel" && cfg_.voxel > 0) {
    // Open-addressing set of voxel keys, reused between frames (slot free when stamp != gen).
    std::size_t buckets = 1024;
    while (buckets < out.size() * 2) buckets <<= 1;
    if (keys_.size() < buckets) keys_.assign(buckets, 0), stamp_.assign(buckets, 0), gen_ = 0;
    if (++gen_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), gen_ = 1;
    const std::size_t mask = keys_.size() - 1;
    const double inv = 1.0 / cfg_.voxel;
    const auto u = [&](float v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv)) +
                                        (1 << 20)) &
             0x1FFFFF;
    };
    std::size_t w = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::uint64_t key = (u(out[i].x) << 42) | (u(out[i].y) << 21) | u(out[i].z);
      std::size_t s = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
      bool seen = false;
      for (; stamp_[s] == gen_; s = (s + 1) & mask)
        if (keys_[s] == key) {
          seen = true;
          break;
        }
      if (seen) continue;
      stamp_[s] = gen_, keys_[s] = key;
      out[w++] = out[i];
    }
    out.resize(w);
  }
  st.downsampled = before - out.size();
  st.out = out.size();
  return st;
}

}  // namespace peral::lidar_ingest
