#include "peral/mapping/return_heights.hpp"

#include <bit>
#include <cmath>

#include "floor_int.hpp"

namespace peral::mapping {

namespace {

constexpr std::int64_t kHalf = std::int64_t{1} << 20;  // 21 bits per axis: +-52 km at 5 cm

std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (static_cast<std::uint64_t>(ix + kHalf) << 42) |
         (static_cast<std::uint64_t>(iy + kHalf) << 21) | static_cast<std::uint64_t>(iz + kHalf);
}

}  // namespace

ReturnHeights::ReturnHeights(const ReturnHeightsConfig& cfg) : cfg_(cfg), factor_(1.0 / cfg.voxel) {
  rehash(1024);
}

void ReturnHeights::rehash(std::size_t capacity) {
  std::vector<Slot> old(capacity);
  old.swap(slots_);
  shift_ = 64 - std::countr_zero(capacity);
  size_ = 0;
  for (const Slot& s : old)
    if (s.key != kEmpty) *insert(s.key) = s.cell;
}

std::size_t ReturnHeights::slot_of(std::uint64_t k) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = home(k);; i = (i + 1) & mask) {
    if (slots_[i].key == k) return i;
    if (slots_[i].key == kEmpty) return kAbsent;
  }
}

ReturnHeights::Cell* ReturnHeights::insert(std::uint64_t k) {
  if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());  // load factor <= 1/2
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = home(k);; i = (i + 1) & mask) {
    if (slots_[i].key == k) return &slots_[i].cell;
    if (slots_[i].key == kEmpty) {
      slots_[i] = Slot{k, Cell{}};
      ++size_;
      return &slots_[i].cell;
    }
  }
}

void ReturnHeights::erase(std::uint64_t k) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = home(k);
  for (;; i = (i + 1) & mask) {
    if (slots_[i].key == kEmpty) return;
    if (slots_[i].key == k) break;
  }
  // Move later entries of the probe run back into the hole unless they would leave their home.
  for (std::size_t j = (i + 1) & mask; slots_[j].key != kEmpty; j = (j + 1) & mask) {
    const std::size_t h = home(slots_[j].key);
    const bool between = i <= j ? (i < h && h <= j) : (i < h || h <= j);
    if (between) continue;  // its home lies after the hole: it stays reachable
    slots_[i] = slots_[j];
    i = j;
  }
  slots_[i] = Slot{};
  --size_;
}

bool ReturnHeights::key(const Eigen::Vector3f& p, std::uint64_t& k) const {
  // OctoMap's coordToKey: floor(coordinate / resolution), in double, so that a return lands in
  // the voxel the map put it in even right at a boundary.
  // (floor(t) is in [-kHalf, kHalf) exactly when t is: the bounds are integers.)
  std::int64_t i[3];
  for (int a = 0; a < 3; ++a) {
    const double t = factor_ * double(p[a]);
    if (!(t >= double(-kHalf) && t < double(kHalf))) return false;  // also NaN
    i[a] = floor_int(t);
  }
  k = pack(i[0], i[1], i[2]);
  return true;
}

void ReturnHeights::add(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin) {
  const float rmin = float(cfg_.min_range), rmax = float(cfg_.max_range);
  const float zmin = float(cfg_.z_min), zmax = float(cfg_.z_max);
  // 1. The kept returns' keys, in frame order.
  frame_keys_.clear();
  frame_z_.clear();
  for (const auto& p : points) {
    if (!(p.z() >= zmin && p.z() <= zmax)) continue;  // also drops NaN
    const float r = (p - origin).norm();
    if (!(r >= rmin && r <= rmax)) continue;
    std::uint64_t k;
    if (!key(p, k)) continue;
    frame_keys_.push_back(k);
    frame_z_.push_back(p.z());
  }
  // 2. Into their cells, in the same order (a cell's running mean depends on it), each key's
  //    home slot fetched a few returns ahead: a large table's lookups are cache misses.
  constexpr std::size_t kAhead = 12;
  const std::size_t n = frame_keys_.size();
  for (std::size_t j = 0; j < n; ++j) {
    if (j + kAhead < n) __builtin_prefetch(&slots_[home(frame_keys_[j + kAhead])]);
    const std::uint64_t k = frame_keys_[j];
    const float z = frame_z_[j];
    const std::size_t i = slot_of(k);
    Cell* cell = i == kAbsent ? nullptr : &slots_[i].cell;
    if (!cell) {
      if (size_ >= cfg_.max_voxels) {
        ++dropped_;
        continue;
      }
      cell = insert(k);
    }
    auto& c = *cell;
    c.highest = std::max(c.highest, z);
    ++c.count;
    c.mean += (z - c.mean) / float(c.count);  // running mean: no large float sums
  }
}

const ReturnHeights::Cell* ReturnHeights::find(const Eigen::Vector3f& p) const {
  std::uint64_t k;
  if (!key(p, k)) return nullptr;
  const std::size_t i = slot_of(k);
  return i == kAbsent ? nullptr : &slots_[i].cell;
}

float ReturnHeights::highest(const Eigen::Vector3f& p) const {
  const Cell* c = find(p);
  return c ? c->highest : kNone;
}

float ReturnHeights::mean(const Eigen::Vector3f& p) const {
  const Cell* c = find(p);
  return c ? c->mean : kNone;
}

void ReturnHeights::forget(const octomap::OcTreeKey& key) {
  constexpr std::int64_t kOctoHalf = 32768;  // OctoMap's tree_max_val at depth 16
  erase(pack(std::int64_t(key[0]) - kOctoHalf, std::int64_t(key[1]) - kOctoHalf,
             std::int64_t(key[2]) - kOctoHalf));
}

void ReturnHeights::forget_freed(std::span<const VoxelChange> changes) {
  for (const auto& c : changes)
    if (c.from == VoxelState::Occupied && !c.occupied()) forget(c.key);
}

}  // namespace peral::mapping
