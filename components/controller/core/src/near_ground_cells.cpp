#include "peral/controller/near_ground_cells.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

namespace {
constexpr int kDepth = 16;                  // OcTree keys: 16 bits, leaves at depth 16
constexpr int kMaxVal = 1 << (kDepth - 1);  // OctoMap's tree_max_val
}  // namespace

// Walks the binary stream as OccupancyOcTreeBase::readBinaryNode does: per node two bytes of
// 2-bit child codes (0 unknown, 1 free leaf, 2 occupied leaf, 3 inner), then the inner children
// in order. Child i sets key bit (15 - depth) of x (i & 1), y (i & 2), z (i & 4), as
// OcTreeBaseImpl::computeChildIdx reads it.
struct NearGroundDecoder {
  const std::uint8_t* d;
  std::size_t n, pos{0};
  std::vector<std::uint16_t> zkeys;  // sample heights' keys, ascending
  NearGroundCells& out;
  std::string why;

  bool node(int depth, std::uint32_t kx, std::uint32_t ky, std::uint32_t kz) {
    if (n - pos < 2) return fail("truncated at byte " + std::to_string(pos));
    const unsigned bits = static_cast<unsigned>(d[pos] | d[pos + 1] << 8);
    pos += 2;
    const int shift = kDepth - 1 - depth;  // the key bit this node's children decide
    for (int i = 0; i < 8; ++i) {
      const unsigned code = (bits >> (2 * i)) & 3u;
      const std::uint32_t cx = kx | (std::uint32_t(i & 1) << shift),
                          cy = ky | (std::uint32_t((i >> 1) & 1) << shift),
                          cz = kz | (std::uint32_t((i >> 2) & 1) << shift);
      if (code == 2) leaf(shift, cx, cy, cz);
      if (code == 3 && depth + 1 >= kDepth)
        return fail("inner node below depth 16 at byte " + std::to_string(pos - 2));
    }
    for (int i = 0; i < 8; ++i) {
      if (((bits >> (2 * i)) & 3u) != 3u) continue;
      if (!node(depth + 1, kx | (std::uint32_t(i & 1) << shift),
                ky | (std::uint32_t((i >> 1) & 1) << shift),
                kz | (std::uint32_t((i >> 2) & 1) << shift)))
        return false;
    }
    return true;
  }

  // An occupied leaf covering 2^size_bits keys per axis from (kx, ky, kz).
  void leaf(int size_bits, std::uint32_t kx, std::uint32_t ky, std::uint32_t kz) {
    const std::uint32_t side = 1u << size_bits;
    bool in_band = false;
    for (auto z : zkeys) in_band |= z >= kz && z < kz + side;
    if (!in_band) return;
    if (side > NearGroundCells::kMaxExpand) {
      out.boxes_.push_back({std::uint16_t(kx), std::uint16_t(kx + side - 1), std::uint16_t(ky),
                            std::uint16_t(ky + side - 1)});
      return;
    }
    for (std::uint32_t x = kx; x < kx + side; ++x)
      for (std::uint32_t y = ky; y < ky + side; ++y) out.columns_.push_back(x << 16 | y);
  }

  bool fail(std::string w) {
    why = std::move(w);
    return false;
  }
};

bool NearGroundCells::key(double c, std::uint16_t& k) const {
  // OcTreeBaseImpl::coordToKeyChecked: floor(resolution_factor * c) + tree_max_val in [0, 2^16).
  if (!std::isfinite(c)) return false;
  const double s = std::floor(factor_ * c);
  if (s < -kMaxVal || s >= kMaxVal) return false;
  k = static_cast<std::uint16_t>(static_cast<int>(s) + kMaxVal);
  return true;
}

std::optional<NearGroundCells> NearGroundCells::from_binary(const std::uint8_t* data, std::size_t n,
                                                            double resolution,
                                                            const GroundCoverageConfig& cfg,
                                                            std::string* why) {
  const auto refuse = [why](std::string w) -> std::optional<NearGroundCells> {
    if (why) *why = std::move(w);
    return std::nullopt;
  };
  if (!std::isfinite(resolution) || resolution <= 0.0)
    return refuse("resolution " + std::to_string(resolution) + " is not positive");
  if (!data || n == 0) return refuse("no octree bytes");
  NearGroundCells c;
  c.resolution_ = resolution;
  c.factor_ = 1.0 / resolution;
  NearGroundDecoder dec{data, n, 0, {}, c, {}};
  // The heights GroundCoverage::compute samples, with its own accumulation.
  for (double z = cfg.z_low + 0.5 * resolution; z < cfg.z_high; z += resolution) {
    std::uint16_t k;
    if (c.key(z, k)) dec.zkeys.push_back(k);
  }
  if (!dec.node(0, 0, 0, 0)) return refuse(dec.why);
  if (dec.pos != n)
    return refuse(std::to_string(n - dec.pos) + " bytes after the tree's end (byte " +
                  std::to_string(dec.pos) + ")");
  // A sorted vector, not a hash set: ~10^5 inserts per map sample, ~2000 lookups per query.
  std::sort(c.columns_.begin(), c.columns_.end());
  c.columns_.erase(std::unique(c.columns_.begin(), c.columns_.end()), c.columns_.end());
  return c;
}

bool NearGroundCells::covered(double x, double y) const {
  std::uint16_t kx, ky;
  if (!key(x, kx) || !key(y, ky)) return false;
  if (std::binary_search(columns_.begin(), columns_.end(), std::uint32_t(kx) << 16 | ky))
    return true;
  for (const Box& b : boxes_)
    if (kx >= b.x0 && kx <= b.x1 && ky >= b.y0 && ky <= b.y1) return true;
  return false;
}

}  // namespace peral::controller
