#include "peral/odometry/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace peral::odometry {
namespace {

constexpr std::uint64_t kEmpty = ~0ULL;

std::size_t hash_key(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  return static_cast<std::size_t>(k);
}

// The k (<= VoxelMap::kMaxK) best candidates so far, sorted by d2: a candidate enters when
// d2 < the k-th (always while fewer are held) and goes after equal ones, so of equal distances
// the one scanned first stays first, as in an insertion sort.
class Best {
 public:
  explicit Best(int k) : k_(k) {}
  float kth() const { return kth_; }  ///< +inf until k are held
  int size() const { return n_; }
#if defined(__SSE2__)
  // Branch-free insertion into 8 lanes (two registers): lane s keeps A[s] if A[s] <= d, takes
  // d if A[s] > d >= A[s-1], else A[s-1] (shift up); the same for the offsets.
  void offer(float d2, std::uint32_t where) {
    const __m128 d = _mm_set1_ps(d2);
    const __m128 g0 = _mm_cmpgt_ps(a0_, d), g1 = _mm_cmpgt_ps(a1_, d);
    if (!(((_mm_movemask_ps(g1) << 4) | _mm_movemask_ps(g0)) & (1 << (k_ - 1)))) return;
    // Shifted up one lane; lane 0 gets +0, and 0 > d2 never holds (d2 >= 0).
    const __m128 s0 = shift(a0_), s1 = shift(a1_, a0_);
    const __m128 p0 = _mm_cmpgt_ps(s0, d), p1 = _mm_cmpgt_ps(s1, d);
    a0_ = blend(p0, s0, blend(g0, d, a0_));
    a1_ = blend(p1, s1, blend(g1, d, a1_));
    const __m128 w = _mm_castsi128_ps(_mm_set1_epi32(static_cast<int>(where)));
    const __m128 i0 = _mm_castsi128_ps(i0_), i1 = _mm_castsi128_ps(i1_);
    i0_ = _mm_castps_si128(blend(p0, shift(i0), blend(g0, w, i0)));
    i1_ = _mm_castps_si128(blend(p1, shift(i1, i0), blend(g1, w, i1)));
    if (n_ < k_) ++n_;
    if (n_ == k_) {
      alignas(16) float a[8];
      _mm_store_ps(a, a0_);
      _mm_store_ps(a + 4, a1_);
      kth_ = a[k_ - 1];
    }
  }
  void get(float* d2, std::uint32_t* where) const {
    alignas(16) float a[8];
    alignas(16) std::uint32_t w[8];
    _mm_store_ps(a, a0_);
    _mm_store_ps(a + 4, a1_);
    _mm_store_si128(reinterpret_cast<__m128i*>(w), i0_);
    _mm_store_si128(reinterpret_cast<__m128i*>(w + 4), i1_);
    for (int s = 0; s < n_; ++s) d2[s] = a[s], where[s] = w[s];
  }

 private:
  static __m128 blend(__m128 m, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
  }
  static __m128 shift(__m128 lo) {
    return _mm_castsi128_ps(_mm_slli_si128(_mm_castps_si128(lo), 4));
  }
  static __m128 shift(__m128 hi, __m128 lo) {
    return _mm_castsi128_ps(_mm_or_si128(_mm_slli_si128(_mm_castps_si128(hi), 4),
                                         _mm_srli_si128(_mm_castps_si128(lo), 12)));
  }
  __m128 a0_{_mm_set1_ps(std::numeric_limits<float>::infinity())}, a1_{a0_};
  __m128i i0_{_mm_setzero_si128()}, i1_{i0_};
#else
  void offer(float d2, std::uint32_t where) {
    if (!(d2 < kth_)) return;
    int s = n_ < k_ ? n_++ : k_ - 1;
    while (s > 0 && a_[s - 1] > d2) {
      a_[s] = a_[s - 1];
      w_[s] = w_[s - 1];
      --s;
    }
    a_[s] = d2;
    w_[s] = where;
    if (n_ == k_) kth_ = a_[k_ - 1];
  }
  void get(float* d2, std::uint32_t* where) const {
    for (int s = 0; s < n_; ++s) d2[s] = a_[s], where[s] = w_[s];
  }

 private:
  float a_[VoxelMap::kMaxK];
  std::uint32_t w_[VoxelMap::kMaxK];
#endif
  int k_;
  int n_{0};
  float kth_{std::numeric_limits<float>::infinity()};
};

}  // namespace

VoxelMap::VoxelMap(VoxelMapConfig cfg)
    : cfg_(cfg), inv_res_(static_cast<float>(1.0 / cfg.resolution)) {
  cfg_.max_points_per_voxel = std::max(1, cfg_.max_points_per_voxel);
  block_ = (std::min(cfg_.max_points_per_voxel, kBlock) + 3) / 4 * 4;  // whole SSE packets
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int l1 = std::abs(x) + std::abs(y) + std::abs(z);
        if ((cfg_.neighbourhood <= 7 && l1 > 1) ||
            (cfg_.neighbourhood > 7 && cfg_.neighbourhood < 27 && l1 > 2))
          continue;
        offsets_.push_back({x, y, z});
      }
  // Centre first: most neighbours come from there.
  std::stable_sort(offsets_.begin(), offsets_.end(), [](const auto& a, const auto& b) {
    return std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]) <
           std::abs(b[0]) + std::abs(b[1]) + std::abs(b[2]);
  });
  // pack(c + o) = pack(c) + pack-delta(o): voxel_coords keeps |c| < 2^20 - 1, so no 21-bit field
  // of a neighbour's key over- or underflows into the next (modular uint64 addition).
  for (const auto& o : offsets_)
    deltas_.push_back(static_cast<std::uint64_t>((static_cast<std::int64_t>(o[0]) << 42) +
                                                 (static_cast<std::int64_t>(o[1]) << 21) + o[2]));
  rehash(1 << 14);
}

inline bool VoxelMap::key_of(const Eigen::Vector3f& p, std::uint64_t& key) const {
  std::array<int, 3> c;
  if (!voxel_coords(p, inv_res_, c)) return false;
  key = pack(c[0], c[1], c[2]);
  return true;
}

inline int VoxelMap::find(std::uint64_t key) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = hash_key(key) & mask;; i = (i + 1) & mask) {
    if (table_[i].key == key) return table_[i].voxel;
    if (table_[i].key == kEmpty) return -1;
  }
}

void VoxelMap::table_insert(std::uint64_t key, int idx) {
  const std::size_t mask = table_.size() - 1;
  std::size_t i = hash_key(key) & mask;
  while (table_[i].key != kEmpty) i = (i + 1) & mask;
  table_[i] = {key, idx};
}

void VoxelMap::rehash(std::size_t buckets) {
  table_.assign(buckets, Slot{kEmpty, -1});
  for (std::size_t i = 0; i < voxels_.size(); ++i)
    table_insert(voxels_[i].key, static_cast<int>(i));
}

int VoxelMap::new_block() {
  if (!free_.empty()) {
    const int b = free_.back();
    free_.pop_back();
    next_[static_cast<std::size_t>(b)] = -1;
    return b;
  }
  const int b = static_cast<int>(next_.size());
  if ((next_.size() + 1) * 3 * static_cast<std::size_t>(block_) > 0xFFFFFFFFu)
    throw std::length_error("VoxelMap: more points than 32-bit offsets address");
  next_.push_back(-1);
  soa_.resize(soa_.size() + 3 * static_cast<std::size_t>(block_));
  return b;
}

void VoxelMap::insert(const std::vector<Eigen::Vector3f>& world_points) {
  const float min_d2 = static_cast<float>(cfg_.min_point_dist * cfg_.min_point_dist);
  const float res = static_cast<float>(cfg_.resolution);
  const auto B = static_cast<std::size_t>(block_);
  for (const auto& p : world_points) {
    std::uint64_t key;
    if (!key_of(p, key)) {
      ++refused_;
      continue;
    }
    int idx = find(key);
    if (idx < 0) {
      if ((voxels_.size() + 1) * 2 > table_.size()) rehash(table_.size() * 2);  // load <= 0.5
      idx = static_cast<int>(voxels_.size());
      const Eigen::Vector3f c = ((p * inv_res_).array().floor() + 0.5f).matrix() * res;
      const int b = new_block();
      voxels_.push_back({key, c, 0, b, b});
      table_insert(key, idx);
    }
    Voxel& v = voxels_[static_cast<std::size_t>(idx)];
    if (v.n >= cfg_.max_points_per_voxel) continue;
    bool near = false;
    int left = v.n;
    for (int b = v.first; left > 0 && !near; b = next_[static_cast<std::size_t>(b)]) {
      const float* X = &soa_[static_cast<std::size_t>(b) * 3 * B];
      const float* Y = X + B;
      const float* Z = Y + B;
      const int m = std::min(left, block_);
      for (int i = 0; i < m; ++i) {
        const float dx = X[i] - p.x(), dy = Y[i] - p.y(), dz = Z[i] - p.z();
        if (dx * dx + (dy * dy + dz * dz) < min_d2) {  // (q - p).squaredNorm()
          near = true;
          break;
        }
      }
      left -= m;
    }
    if (near) continue;
    if (v.n > 0 && v.n % block_ == 0) {  // last block full: chain a new one
      const int b = new_block();
      next_[static_cast<std::size_t>(v.last)] = b;
      v.last = b;
    }
    float* X =
        &soa_[static_cast<std::size_t>(v.last) * 3 * B + static_cast<std::size_t>(v.n % block_)];
    X[0] = p.x(), X[B] = p.y(), X[2 * B] = p.z();
    ++v.n;
    ++num_points_;
  }
}

void VoxelMap::knn(const Eigen::Vector3f& q, int k, float max_d2, Knn& out) const {
  k = std::clamp(k, 1, kMaxK);
  out.n = 0;
  std::array<int, 3> c;
  if (!voxel_coords(q, inv_res_, c)) return;
  // Distance from q to the lower / upper face of its voxel per axis, less a slack far above the
  // float rounding of the voxel assignment and of d2 (~1e-7 of the coordinate): a lower bound
  // of the distance to any point of a neighbour voxel.
  const float res = static_cast<float>(cfg_.resolution);
  float below[3], above[3];
  for (int a = 0; a < 3; ++a) {
    const float slack = 1e-4f + 1e-6f * std::abs(q[a]);
    below[a] = std::max(0.0f, q[a] - static_cast<float>(c[a]) * res - slack);
    above[a] = std::max(0.0f, static_cast<float>(c[a] + 1) * res - q[a] - slack);
  }
  const std::uint64_t base = pack(c[0], c[1], c[2]);
  const auto B = static_cast<std::size_t>(block_);
  if (std::isnan(max_d2)) max_d2 = std::numeric_limits<float>::infinity();  // compares as never
  // Candidates: d2 <= max_d2 and < the k-th best so far (Best); points are found by their
  // offset in soa_ and copied out at the end.
  Best best(k);
  for (std::size_t j = 0; j < offsets_.size(); ++j) {
    const auto& o = offsets_[j];
    // A voxel none of whose points could enter the result is skipped before its lookup: the
    // same points are inserted in the same order as without the bound, so the result is
    // identical.
    float lb2 = 0.0f;
    for (int a = 0; a < 3; ++a) {
      const float g = o[a] < 0 ? below[a] : o[a] > 0 ? above[a] : 0.0f;
      lb2 += g * g;
    }
    if (lb2 > max_d2 || lb2 >= best.kth()) continue;
    const int idx = find(base + deltas_[j]);
    if (idx < 0) continue;
    const Voxel& v = voxels_[static_cast<std::size_t>(idx)];
    int left = v.n;
    for (int b = v.first; left > 0; b = next_[static_cast<std::size_t>(b)]) {
      const std::size_t x0 = static_cast<std::size_t>(b) * 3 * B;
      const float* X = &soa_[x0];
      const float* Y = X + B;
      const float* Z = Y + B;
      const int m = std::min(left, block_);
      left -= m;
      const auto w0 = static_cast<std::uint32_t>(x0);
#if defined(__SSE2__)
      // Four distances at a time, each exactly the scalar dx dx + (dy dy + dz dz) that
      // (p - q).squaredNorm() computes (Eigen's unrolled reduction splits 3 as 1 + 2); the
      // lanes that can pass go to Best in point order, so the result is the scalar loop's.
      const __m128 qx = _mm_set1_ps(q.x()), qy = _mm_set1_ps(q.y()), qz = _mm_set1_ps(q.z());
      for (int i = 0; i < m; i += 4) {
        const __m128 dx = _mm_sub_ps(_mm_loadu_ps(X + i), qx);
        const __m128 dy = _mm_sub_ps(_mm_loadu_ps(Y + i), qy);
        const __m128 dz = _mm_sub_ps(_mm_loadu_ps(Z + i), qz);
        const __m128 d2 =
            _mm_add_ps(_mm_mul_ps(dx, dx), _mm_add_ps(_mm_mul_ps(dy, dy), _mm_mul_ps(dz, dz)));
        int mask = _mm_movemask_ps(_mm_cmple_ps(d2, _mm_set1_ps(std::min(max_d2, best.kth()))));
        if (m - i < 4) mask &= (1 << (m - i)) - 1;  // lanes past the voxel's last point
        if (!mask) continue;
        alignas(16) float d[4];
        _mm_store_ps(d, d2);
        for (; mask; mask &= mask - 1) {
          const int l = __builtin_ctz(static_cast<unsigned>(mask));
          best.offer(d[l], w0 + static_cast<std::uint32_t>(i + l));
        }
      }
#else
      for (int i = 0; i < m; ++i) {
        const float dx = X[i] - q.x(), dy = Y[i] - q.y(), dz = Z[i] - q.z();
        const float d2 = dx * dx + (dy * dy + dz * dz);
        if (d2 <= max_d2) best.offer(d2, w0 + static_cast<std::uint32_t>(i));
      }
#endif
    }
  }
  std::array<std::uint32_t, kMaxK> at;
  best.get(out.d2.data(), at.data());
  out.n = best.size();
  for (std::size_t s = 0; s < static_cast<std::size_t>(out.n); ++s)
    out.pts[s] = Eigen::Vector3f(soa_[at[s]], soa_[at[s] + B], soa_[at[s] + 2 * B]);
}

void VoxelMap::prefetch(const Eigen::Vector3f& q, int stage) const {
#if defined(__SSE2__)
  std::array<int, 3> c;
  if (!voxel_coords(q, inv_res_, c)) return;
  const std::uint64_t base = pack(c[0], c[1], c[2]);
  const std::size_t mask = table_.size() - 1;
  const auto B = static_cast<std::size_t>(block_);
  for (const std::uint64_t d : deltas_) {
    if (stage == 0) {
      _mm_prefetch(reinterpret_cast<const char*>(&table_[hash_key(base + d) & mask]), _MM_HINT_T0);
      continue;
    }
    const int idx = find(base + d);  // its slot was prefetched earlier
    if (idx < 0) continue;
    const Voxel& v = voxels_[static_cast<std::size_t>(idx)];
    if (stage == 1) {
      _mm_prefetch(reinterpret_cast<const char*>(&v), _MM_HINT_T0);
      continue;
    }
    const char* blk =
        reinterpret_cast<const char*>(&soa_[static_cast<std::size_t>(v.first) * 3 * B]);
    for (std::size_t off = 0; off < 3 * B * sizeof(float); off += 64)
      _mm_prefetch(blk + off, _MM_HINT_T0);
  }
#else
  (void)q, (void)stage;
#endif
}

std::size_t VoxelMap::prune(const Eigen::Vector3d& centre) {
  const Eigen::Vector3f c = centre.cast<float>();
  const float r2 = static_cast<float>(cfg_.radius * cfg_.radius);
  const std::size_t before = voxels_.size();
  std::size_t removed_pts = 0;
  auto keep_end = std::remove_if(voxels_.begin(), voxels_.end(), [&](const Voxel& v) {
    const bool far = (v.centre - c).squaredNorm() > r2;
    if (far) {
      removed_pts += static_cast<std::size_t>(v.n);
      for (int b = v.first; b >= 0; b = next_[static_cast<std::size_t>(b)]) free_.push_back(b);
    }
    return far;
  });
  voxels_.erase(keep_end, voxels_.end());
  const std::size_t removed = before - voxels_.size();
  if (removed > 0) {
    num_points_ -= removed_pts;
    rehash(table_.size());
  }
  return removed;
}

void VoxelMap::clear() {
  voxels_.clear();
  soa_.clear();
  next_.clear();
  free_.clear();
  num_points_ = 0;
  rehash(1 << 14);
}

std::size_t VoxelMap::memory_bytes() const {
  return table_.capacity() * sizeof(Slot) + voxels_.capacity() * sizeof(Voxel) +
         soa_.capacity() * sizeof(float) + (next_.capacity() + free_.capacity()) * sizeof(int);
}

}  // namespace peral::odometry
