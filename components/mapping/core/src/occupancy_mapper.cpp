#include "peral/mapping/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "peral/mapping/morton.hpp"
#include "peral/mapping/octree_binary.hpp"
#include "peral/mapping/see_through_walker.hpp"
#include "sort_unique.hpp"
#include "peral/mapping/voxel_set.hpp"

namespace peral::mapping {

namespace {

VoxelState state_of(float log_odds, float occ_thres) {
  return log_odds >= occ_thres ? VoxelState::Occupied
                               : VoxelState::Free;  // as OcTree::isNodeOccupied
}

/// A node's children array, for prefetching (OcTreeDataNode keeps it protected: a derived class
/// may name it, and the pointer to member it forms applies to any node).
struct ChildrenMember : octomap::OcTreeNode {
  static auto get() { return &ChildrenMember::children; }
};
const void* children_of(const octomap::OcTreeNode* n) {
  return n->*ChildrenMember::get();
}

/// a -= b (both sorted, unique).
void subtract(std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  a.erase(std::set_difference(a.begin(), a.end(), b.begin(), b.end(), a.begin()), a.end());
}

}  // namespace

namespace {
SeeThroughBound::Config bound_config(const MapperConfig& cfg) {
  SeeThroughBound::Config b;
  b.resolution = cfg.resolution;
  b.range = std::min(cfg.see_through_range, cfg.max_range);
  return b;
}
}  // namespace

OccupancyMapper::OccupancyMapper(const MapperConfig& cfg)
    : cfg_(cfg), tree_(cfg.resolution), bound_(bound_config(cfg)) {
  tree_.setProbHit(cfg.prob_hit);
  tree_.setProbMiss(cfg.prob_miss);
  tree_.setClampingThresMin(cfg.clamp_min);
  tree_.setClampingThresMax(cfg.clamp_max);
}

InsertResult OccupancyMapper::insert(const std::vector<Eigen::Vector3f>& points,
                                     const Eigen::Vector3f& origin, double stamp) {
  if (cfg_.plain) return insert_plain(points, origin);
  InsertResult r;
  r.points = points.size();
  if (!origin.allFinite()) {
    r.non_finite = points.size();
    return r;
  }
  occ_.clear();
  free_.clear();
  valid_.clear();
  const float max_r = static_cast<float>(cfg_.max_range),
              min_r = static_cast<float>(cfg_.min_range);
  const float carve_r = static_cast<float>(std::min(cfg_.carve_range, cfg_.max_range));
  const float margin = static_cast<float>(cfg_.carve_end_margin);

  // 1. Endpoints within range -> occupied keys; every finite point is a carving candidate.
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.allFinite()) {
      ++r.non_finite;
      continue;
    }
    const float range = (p - origin).norm();
    if (range < min_r) {
      ++r.too_close;
      continue;
    }
    valid_.push_back(i);
    if (range > max_r) {
      ++r.out_of_range;
      continue;
    }
    octomap::OcTreeKey k;
    if (tree_.coordToKeyChecked(p.x(), p.y(), p.z(), k))
      occ_.push_back(morton::encode(k));
    else
      ++r.out_of_range;
  }
  // 2. Free keys along an evenly spaced, per-frame rotating subset of the rays, each ray
  //    bounded by carve_range and stopped `margin` short of its endpoint.
  if (cfg_.carve && !valid_.empty()) {
    const std::size_t n = valid_.size();
    const std::size_t budget = cfg_.carve_rays > 0 ? static_cast<std::size_t>(cfg_.carve_rays) : n;
    const std::size_t step = (n + budget - 1) / budget;  // ceil: at most carve_rays rays
    const octomap::point3d o(origin.x(), origin.y(), origin.z());
    for (std::size_t j = frames_ % step; j < n; j += step) {
      const Eigen::Vector3f d = points[valid_[j]] - origin;
      const float range = d.norm();
      const float len = std::min(range - margin, carve_r);
      if (len <= cfg_.resolution) continue;
      const Eigen::Vector3f e = origin + d * (len / range);
      if (!tree_.computeRayKeys(o, octomap::point3d(e.x(), e.y(), e.z()), ray_)) continue;
      ++r.rays;
      for (const auto& k : ray_) free_.push_back(morton::encode(k));
    }
  }
  // 3. Each distinct voxel once; a voxel hit in this frame is never also carved.
  sort_unique(occ_, sort_tmp_);
  sort_unique(free_, sort_tmp_);
  subtract(free_, occ_);
  // 4. Update each voxel once, lazily (finish() refreshes inner nodes); leaves already clamped
  //    in the update's direction are skipped (most of them once the map is warm). Hits first,
  //    so that the seen-through walk counts this frame's surfaces as occupied.
  trim_journal();
  update_sorted(occ_, Update::Hit, r);
  if (stale_rule()) age(std::isfinite(stamp) ? stamp : 0.1 * static_cast<double>(frames_));
  // 5. Seen-through: occupied voxels that rays cross with free space between them and the
  //    surface they hit (see_through_walker.hpp) are set to a single miss's log-odds, so one
  //    look through a voxel a moving object left clears it; hit again, it is occupied again.
  through_.clear();
  if (cfg_.carve && cfg_.see_through && !valid_.empty()) {
    SeeThroughWalker walker(index_, cfg_.resolution), stale_walker(stale_, cfg_.resolution);
    const float st_r = static_cast<float>(std::min(cfg_.see_through_range, cfg_.max_range));
    const Eigen::Vector3d od = origin.cast<double>();
    const bool bounded = cfg_.see_through_bound, stale = stale_rule();
    // The bound must hold every candidate now: the stale voxels (this frame's newly stale ones
    // too), or every occupied voxel (this frame's hits too). The walk itself runs on all
    // occupied voxels (the gap rule is the full one) from there: no candidate is entered
    // before the bound, and whether a voxel is reported depends only on the voxels after it.
    if (bounded) {
      if (!bound_.covers(od) || bound_dirty_ || (!stale && bound_cursor_ < journal_base_)) {
        bound_.rebuild(see_through_candidates(), od);
        r.see_through_rebuild = true;
      } else if (stale) {
        for (const auto& k : newly_stale_) bound_.add(k);
      } else {
        for (std::size_t j = bound_cursor_ - journal_base_; j < journal_.size(); ++j)
          if (journal_[j].occupied()) bound_.add(journal_[j].key);
      }
      bound_cursor_ = change_cursor();
      bound_dirty_ = false;
    }
    newly_stale_.clear();
    for (const auto i : valid_) {
      const Eigen::Vector3f d = points[i] - origin;
      const float range = d.norm();
      const Eigen::Vector3f e =
          range > st_r ? Eigen::Vector3f(origin + d * (st_r / range)) : points[i];
      const double from =
          bounded ? bound_.lower_bound(od, (e.cast<double>() - od).normalized()) : 0.0;
      if (stale) {  // what it sees through of the stale voxels alone: a superset (below)
        probe_.clear();
        r.see_through_steps += stale_walker.walk(origin, e, margin, probe_, from);
        if (probe_.empty()) continue;
      }
      r.see_through_steps += walker.walk(origin, e, margin, through_, from);
    }
    r.see_through_blocks = walker.blocks_visited() + stale_walker.blocks_visited();
    if (stale)
      through_.erase(
          std::remove_if(through_.begin(), through_.end(),
                         [&](std::uint64_t k) { return !stale_.contains(VoxelSet::unpack(k)); }),
          through_.end());
    for (auto& k : through_) k = morton::encode(VoxelSet::unpack(k));
    sort_unique(through_, sort_tmp_);
    subtract(through_, occ_);
    subtract(free_, through_);
  }
  update_sorted(free_, Update::Miss, r);
  update_sorted(through_, Update::SeenThrough, r);
  if (!newly_stale_.empty()) {  // (not walked: the bound takes them at its next rebuild)
    newly_stale_.clear();
    bound_dirty_ = true;
  }
  if (stale_rule()) r.see_through_stale = stale_count_;
  // Without finish() for long (no octomap reader, no save) the touched paths would pile up:
  // de-duplicate them, and past the cap let the next finish() walk the whole tree instead.
  if (touched_.size() > kMaxTouched) {
    sort_unique(touched_, sort_tmp_);
    if (touched_.size() > kMaxTouched / 2) touched_.clear(), finish_all_ = true;
  }
  if (serial_dirty_.size() > kMaxTouched) {  // (nobody asked for the stream for long)
    sort_unique(serial_dirty_, sort_tmp_);
    if (serial_dirty_.size() > kMaxTouched / 2) serial_dirty_.clear(), serial_all_dirty_ = true;
  }
  r.seen_through = through_.size();
  r.free_updates = free_.size();
  r.occupied_updates = occ_.size();
  r.inserted = true;
  ++frames_;
  dirty_ = true;
  return r;
}

InsertResult OccupancyMapper::insert_plain(const std::vector<Eigen::Vector3f>& points,
                                           const Eigen::Vector3f& origin) {
  InsertResult r;
  r.points = points.size();
  octomap::Pointcloud pc;
  pc.reserve(points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) {
      ++r.non_finite;
      continue;
    }
    if ((p - origin).norm() < cfg_.min_range) {
      ++r.too_close;
      continue;
    }
    pc.push_back(p.x(), p.y(), p.z());
  }
  tree_.insertPointCloud(pc, octomap::point3d(origin.x(), origin.y(), origin.z()), cfg_.max_range,
                         false, false);
  r.rays = pc.size();
  r.inserted = true;
  ++frames_;
  return r;
}

// OcTree::updateNode(key, hit/miss, lazy_eval = true) for Morton-sorted keys: same node
// creation, pruned-leaf expansion, clamping and early exit as updateNode, so the tree is the one
// updateNode would build; on the way it records each voxel's state before and after (counts,
// journal) and new inner nodes.
//
// The descent is level-synchronous instead of one key after the other: at each depth, the
// distinct ancestors of the keys (runs of keys sharing a code prefix) become the next depth's
// nodes in one pass. One key's descent is a chain of dependent cache misses (node, its children
// array, the child: ~80 % of the per-key cost); within a pass the nodes are independent, so
// their memory is prefetched a few groups ahead and the misses overlap. The tree is the same:
// which nodes get created or expanded depends only on the set of keys, not on the order in
// which their paths are walked, and the leaves are updated (and journaled) in key order.
void OccupancyMapper::update_sorted(const std::vector<std::uint64_t>& keys, Update op,
                                    InsertResult& r) {
  const float miss = tree_.getProbMissLog();
  const float delta = op == Update::Hit ? tree_.getProbHitLog() : miss;
  const float lmin = tree_.getClampingThresMinLog(), lmax = tree_.getClampingThresMaxLog();
  const float thres = tree_.getOccupancyThresLog();
  // Nothing to do: clamped in the update's direction (Hit, Miss), or no longer above a single
  // miss (SeenThrough).
  auto clamped = [&](float v) {
    return op == Update::Hit ? v >= lmax : op == Update::Miss ? v <= lmin : v <= miss;
  };
  // Voxels known to be clamped in this update's direction are skipped without a descent (the
  // bits are exact: set and cleared below from every value this mapper writes).
  const OccupiedIndex* known = op == Update::Hit    ? &clamped_hit_
                               : op == Update::Miss ? &clamped_miss_
                                                    : nullptr;
  // Bits change only when a voxel enters or leaves a clamp (most updates do neither).
  auto remember = [&](const octomap::OcTreeKey& k, float was, float v) {
    if ((was >= lmax) != (v >= lmax)) clamped_hit_.set(k, v >= lmax);
    if ((was <= lmin) != (v <= lmin)) clamped_miss_.set(k, v <= lmin);
  };
  // `shaped`: the update created or expanded nodes on the voxel's path.
  auto apply = [&](octomap::OcTreeNode* node, std::uint64_t m, const octomap::OcTreeKey& k,
                   VoxelState before, bool shaped) {
    const float was = node->getLogOdds();  // new: 0; expanded: the pruned value it copied
    if (op == Update::SeenThrough)
      node->setLogOdds(miss);
    else
      tree_.updateNodeLogOdds(node, delta);
    const VoxelState after = state_of(node->getLogOdds(), thres);
    note(k, before, after, 1);
    remember(k, was, node->getLogOdds());
    touch(m);
    // The serialized stream holds the tree's shape and each leaf's occupied/free state only.
    if (shaped || before != after) serial_mark(m >> (3 * (16 - kSerialDepth)));
  };
  cand_.clear();
  constexpr std::size_t kMaskAhead = 16;  // [keys]; sorted keys change block every few keys
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const auto m = keys[j];
    if (known && j + kMaskAhead < keys.size() &&
        (keys[j + kMaskAhead] >> 9) != (keys[j + kMaskAhead - 1] >> 9))
      known->prefetch(morton::decode(keys[j + kMaskAhead]));
    if (known && known->contains(morton::decode(m)))
      ++r.clamped_skips;
    else
      cand_.push_back(m);
  }
  std::size_t first = 0;
  if (!cand_.empty() && !tree_.getRoot()) {  // first voxel of the map: let OcTree create the root
    const auto k = morton::decode(cand_[0]);
    auto* leaf = tree_.updateNode(k, delta, true);  // (SeenThrough never sees an empty tree)
    inner_nodes_ = 16;
    note(k, VoxelState::Unknown, state_of(leaf->getLogOdds(), thres), 1);
    remember(k, 0.0f, leaf->getLogOdds());  // a new voxel starts at log-odds 0
    touch(cand_[0]);
    serial_all_dirty_ = true;
    first = 1;
  }
  if (first >= cand_.size()) return;
  // Existing: the node was there; Created: made by this update (so was everything below it);
  // Expanded: a copy of a pruned leaf's value (`before` = that value's state).
  enum : std::uint8_t { Existing, Created, Expanded };
  groups_.clear();
  groups_.push_back({tree_.getRoot(), static_cast<std::uint32_t>(first),
                     static_cast<std::uint32_t>(cand_.size()), Existing, VoxelState::Unknown});
  constexpr std::size_t kAhead = 8;  // prefetch distance [groups]
  auto prefetch_node = [](const octomap::OcTreeNode* n) { __builtin_prefetch(n); };
  for (int d = 0; d < 16; ++d) {
    const int shift = 3 * (15 - d);  // bits of the child index at this depth
    next_groups_.clear();
    const std::size_t n = groups_.size();
    for (std::size_t g = 0; g < n; ++g) {
      if (g + 2 * kAhead < n) prefetch_node(groups_[g + 2 * kAhead].node);
      if (g + kAhead < n) {  // its children array: 8 pointers, not always in one cache line
        if (const auto* c = children_of(groups_[g + kAhead].node))
          __builtin_prefetch(c), __builtin_prefetch(reinterpret_cast<const char*>(c) + 63);
      }
      Group grp = groups_[g];
      octomap::OcTreeNode* node = grp.node;
      if (grp.state == Existing && !tree_.nodeHasChildren(node)) {  // pruned leaf covering them
        const float v = node->getLogOdds();
        if (clamped(v)) {
          r.clamped_skips += grp.end - grp.begin;
          continue;
        }
        grp.before = state_of(v, thres);
        grp.state = Expanded;
      }
      if (grp.state == Expanded && !tree_.nodeHasChildren(node)) {
        tree_.expandNode(node);  // children copy the pruned value (OcTree does the same)
        ++inner_nodes_;
      }
      // Runs of keys with the same child index (sorted: contiguous, ascending).
      for (std::uint32_t j = grp.begin; j < grp.end;) {
        const std::uint64_t prefix = cand_[j] >> shift;
        std::uint32_t e = j + 1;
        if (e < grp.end && (cand_[e] >> shift) == prefix) {
          const std::uint64_t last = prefix << shift | ((std::uint64_t{1} << shift) - 1);
          e = static_cast<std::uint32_t>(
              std::upper_bound(cand_.begin() + e, cand_.begin() + grp.end, last) - cand_.begin());
        }
        const unsigned pos = static_cast<unsigned>(prefix) & 7u;
        std::uint8_t state = grp.state;
        octomap::OcTreeNode* child;
        if (tree_.nodeChildExists(node, pos)) {
          child = tree_.getNodeChild(node, pos);
        } else {
          if (!tree_.nodeHasChildren(node)) ++inner_nodes_;
          child = tree_.createNodeChild(node, pos);
          state = Created;
        }
        next_groups_.push_back({child, j, e, state, grp.before});
        j = e;
      }
    }
    groups_.swap(next_groups_);
  }
  // Leaves (one group per key), in key order.
  const std::size_t n = groups_.size();
  for (std::size_t g = 0; g < n; ++g) {
    if (g + kAhead < n) prefetch_node(groups_[g + kAhead].node);
    const Group& grp = groups_[g];
    octomap::OcTreeNode* node = grp.node;
    const std::uint64_t m = cand_[grp.begin];
    const auto k = morton::decode(m);
    VoxelState before = grp.before;  // Expanded
    if (grp.state == Created) {
      before = VoxelState::Unknown;
    } else if (grp.state == Existing) {
      if (clamped(node->getLogOdds())) {
        ++r.clamped_skips;
        continue;
      }
      before = state_of(node->getLogOdds(), thres);
    }
    apply(node, m, k, before, grp.state != Existing);
  }
}

void OccupancyMapper::note(const octomap::OcTreeKey& k, VoxelState from, VoxelState to,
                           std::size_t voxels) {
  if (from == to) return;
  auto count = [&](VoxelState s) -> std::size_t* {
    return s == VoxelState::Occupied ? &counts_.occupied
           : s == VoxelState::Free   ? &counts_.free
                                     : nullptr;
  };
  if (auto* c = count(from)) *c -= voxels;
  if (auto* c = count(to)) *c += voxels;
  if (from == VoxelState::Occupied || to == VoxelState::Occupied) {
    journal_.push_back({k, from, to});
    index_.set(k, to == VoxelState::Occupied);
    if (from == VoxelState::Occupied && stale_rule()) unstale(k);
  }
}

void OccupancyMapper::unstale(const octomap::OcTreeKey& k) {
  if (!stale_.contains(k)) return;
  stale_.set(k, false);
  --stale_count_;
}

// see_through_after: this frame's hits are fresh (their last hit now); the hits of the frames
// at least see_through_after old whose voxels were not hit since and are still occupied go
// stale (a voxel that turned free and occupied again was hit again). Per frame: its hits twice
// (now and when aged), no scan of the map.
void OccupancyMapper::age(double stamp) {
  const auto frame = static_cast<std::uint32_t>(frames_ + 1);  // (> LastHitIndex::kNever)
  for (const auto m : occ_) {
    last_hit_.set(m, frame);
    unstale(morton::decode(m));
  }
  std::vector<std::uint64_t> keys;
  if (!spare_keys_.empty()) {
    keys = std::move(spare_keys_.back());
    spare_keys_.pop_back();
  }
  keys.assign(occ_.begin(), occ_.end());
  hit_frames_.push_back({stamp, frame, std::move(keys)});
  while (!hit_frames_.empty() && hit_frames_.front().stamp + cfg_.see_through_after <= stamp) {
    auto& f = hit_frames_.front();
    for (const auto m : f.keys) {
      if (last_hit_.get(m) != f.frame) continue;
      const auto k = morton::decode(m);
      if (index_.contains(k) && !stale_.contains(k)) {
        stale_.set(k, true);
        ++stale_count_;
        newly_stale_.push_back(k);
      }
    }
    f.keys.clear();
    spare_keys_.push_back(std::move(f.keys));
    hit_frames_.pop_front();
  }
}

void OccupancyMapper::trim_journal() {
  const std::size_t cap = std::max<std::size_t>(cfg_.change_log_capacity, 1);
  if (journal_.size() <= cap) return;
  const std::size_t drop = journal_.size() - cap / 2;  // amortized: trim rarely, in one move
  journal_.erase(journal_.begin(), journal_.begin() + static_cast<std::ptrdiff_t>(drop));
  journal_base_ += drop;
}

ChangeBatch OccupancyMapper::changes_since(std::uint64_t cursor) const {
  ChangeBatch b;
  b.next = change_cursor();
  if (cfg_.plain) {
    b.complete = false;
    return b;
  }
  if (cursor < journal_base_) {
    b.complete = false;
    cursor = journal_base_;
  }
  if (cursor >= b.next) return b;
  b.changes = std::span<const VoxelChange>(journal_.data() + (cursor - journal_base_),
                                           journal_.data() + journal_.size());
  return b;
}

void OccupancyMapper::finish() {
  if (!dirty_) return;
  const std::size_t before = tree_.size();
  if (cfg_.plain || finish_all_) {
    tree_.updateInnerOccupancy();
    tree_.prune();
    touched_.clear();
    finish_all_ = false;
    serial_all_dirty_ = true;
  } else {
    finish_touched();
  }
  dirty_ = false;
  // Each pruned node lost its 8 leaf children and became a leaf itself.
  inner_nodes_ -= (before - tree_.size()) / 8;
}

// OcTree::updateInnerOccupancy() + prune() restricted to the ancestors of the voxels updated
// since the last finish(): every other subtree is unchanged since then, so its inner values are
// current and it holds nothing collapsible (prune() leaves none). Bottom-up, level by level as
// prune() goes: at each level a node's value becomes its children's maximum, then it is
// collapsed if its 8 children are equal leaves. Same tree as the full walks (tested), at the
// cost of the touched paths instead of the whole tree. The ancestors are found first, top-down
// in one pass per depth as update_sorted() does (prefetched, so the misses overlap); pruning a
// depth-d node deletes only nodes below depth d, so the stored nodes of depths <= d stay valid.
void OccupancyMapper::finish_touched() {
  auto& codes = touched_;  // Morton codes of the depth-15 ancestors (parents of the leaves)
  sort_unique(codes, sort_tmp_);
  if (codes.empty() || !tree_.getRoot()) {
    codes.clear();
    return;
  }
  constexpr std::size_t kAhead = 8;  // prefetch distance [nodes]
  // 1. The existing nodes on the codes' paths, per depth, in Morton order.
  for (auto& l : levels_) l.clear();
  groups_.clear();
  groups_.push_back(
      {tree_.getRoot(), 0, static_cast<std::uint32_t>(codes.size()), 0, VoxelState::Unknown});
  for (int d = 0; d < 16; ++d) {
    auto& level = levels_[static_cast<std::size_t>(d)];
    const int shift = 3 * (14 - d);  // bits of the child index at this depth (codes of depth 15)
    next_groups_.clear();
    const std::size_t n = groups_.size();
    for (std::size_t g = 0; g < n; ++g) {
      if (g + 2 * kAhead < n) __builtin_prefetch(groups_[g + 2 * kAhead].node);
      if (g + kAhead < n) {
        if (const auto* c = children_of(groups_[g + kAhead].node))
          __builtin_prefetch(c), __builtin_prefetch(reinterpret_cast<const char*>(c) + 63);
      }
      const Group& grp = groups_[g];
      level.push_back({grp.node, codes[grp.begin] >> (3 * (15 - d))});
      if (d == 15) continue;
      for (std::uint32_t j = grp.begin; j < grp.end;) {
        const std::uint64_t prefix = codes[j] >> shift;
        std::uint32_t e = j + 1;
        if (e < grp.end && (codes[e] >> shift) == prefix) {
          const std::uint64_t last = prefix << shift | ((std::uint64_t{1} << shift) - 1);
          e = static_cast<std::uint32_t>(
              std::upper_bound(codes.begin() + e, codes.begin() + grp.end, last) - codes.begin());
        }
        const unsigned pos = static_cast<unsigned>(prefix) & 7u;
        if (tree_.nodeChildExists(grp.node, pos))  // (a missing child: the path ends here)
          next_groups_.push_back({tree_.getNodeChild(grp.node, pos), j, e, 0, VoxelState::Unknown});
        j = e;
      }
    }
    groups_.swap(next_groups_);
  }
  // 2. Bottom-up: inner values and pruning, the children of a node prefetched a few ahead.
  for (int d = 15; d >= 0; --d) {
    const auto& level = levels_[static_cast<std::size_t>(d)];
    const std::size_t n = level.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (i + 2 * kAhead < n) {
        if (const auto* c = children_of(level[i + 2 * kAhead].node))
          __builtin_prefetch(c), __builtin_prefetch(reinterpret_cast<const char*>(c) + 63);
      }
      if (i + kAhead < n) {
        if (const auto* c = static_cast<const octomap::AbstractOcTreeNode* const*>(
                children_of(level[i + kAhead].node)))
          for (int k = 0; k < 8; ++k)
            if (c[k]) __builtin_prefetch(c[k]);
      }
      octomap::OcTreeNode* node = level[i].node;
      if (!tree_.nodeHasChildren(node)) continue;
      node->updateOccupancyChildren();
      // (prune() never collapses the root; a collapse above kSerialDepth changes no piece: the
      // pieces below it were marked when their own nodes collapsed)
      if (d > 0 && tree_.pruneNode(node) && d >= kSerialDepth)
        serial_mark(level[i].code >> (3 * (d - kSerialDepth)));
    }
  }
  codes.clear();
}

const std::vector<std::uint8_t>& OccupancyMapper::write_binary_data() {
  finish();
  auto& out = serial_bytes_[serial_cur_ ^= 1];
  out.clear();
  auto& next = serial_index_[serial_cur_];
  next.clear();
  if (cfg_.plain || !tree_.getRoot()) {
    append_octree_binary_data(tree_, out);
    return out;
  }
  auto& prev = serial_index_[serial_cur_ ^ 1];
  if (serial_all_dirty_) prev.clear();
  serial_all_dirty_ = false;
  sort_unique(serial_dirty_, sort_tmp_);
  SerialCursor cur{prev, serial_bytes_[serial_cur_ ^ 1], 0, 0};
  write_node(tree_.getRoot(), 0, 0, out, cur);
  serial_dirty_.clear();
  return out;
}

// octree_binary.hpp's stream above kSerialDepth; the depth-kSerialDepth subtrees come in
// ascending code order, and each one not marked since the last call is copied from that call's
// bytes (both lists sorted: cursors, no lookups), the others written again.
void OccupancyMapper::write_node(const octomap::OcTreeNode* node, int depth, std::uint64_t code,
                                 std::vector<std::uint8_t>& out, SerialCursor& cur) {
  const unsigned bits = octree_binary_record(tree_, node);
  out.push_back(static_cast<std::uint8_t>(bits & 0xffu));
  out.push_back(static_cast<std::uint8_t>(bits >> 8));
  for (unsigned i = 0; i < 8; ++i) {
    if (((bits >> (2 * i)) & 3u) != 3u) continue;  // (not a child with children)
    const auto* child = tree_.getNodeChild(node, i);
    const std::uint64_t c = code << 3 | i;
    if (depth + 1 < kSerialDepth) {
      write_node(child, depth + 1, c, out, cur);
      continue;
    }
    while (cur.piece < cur.pieces.size() && cur.pieces[cur.piece].code < c) ++cur.piece;
    while (cur.dirty < serial_dirty_.size() && serial_dirty_[cur.dirty] < c) ++cur.dirty;
    const std::size_t start = out.size();
    if (cur.piece < cur.pieces.size() && cur.pieces[cur.piece].code == c &&
        !(cur.dirty < serial_dirty_.size() && serial_dirty_[cur.dirty] == c)) {
      const auto& p = cur.pieces[cur.piece];
      out.insert(out.end(), cur.bytes.begin() + p.offset, cur.bytes.begin() + p.offset + p.size);
    } else {
      append_octree_binary_node(tree_, child, out);
    }
    serial_index_[serial_cur_].push_back(
        {c, static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(out.size() - start)});
  }
}

std::size_t OccupancyMapper::memory_bytes() const {
  if (cfg_.plain) return tree_.memoryUsage();
  using Base = octomap::OcTreeBaseImpl<octomap::OcTreeNode, octomap::AbstractOccupancyOcTree>;
  // Same formula as OcTreeBaseImpl::memoryUsage(), whose leaf count walks the whole tree.
  return sizeof(Base) + tree_.memoryUsageNode() * tree_.size() +
         inner_nodes_ * sizeof(octomap::OcTreeNode* [8]);
}

std::size_t OccupancyMapper::see_through_memory_bytes() const {
  std::size_t n = last_hit_.memory_bytes();
  for (const auto& f : hit_frames_) n += f.keys.capacity() * sizeof(std::uint64_t);
  for (const auto& k : spare_keys_) n += k.capacity() * sizeof(std::uint64_t);
  return n;
}

VoxelCounts OccupancyMapper::voxel_counts() const {
  return cfg_.plain ? count_voxels() : counts_;
}

VoxelCounts OccupancyMapper::count_voxels() const {
  VoxelCounts c;
  const unsigned depth = tree_.getTreeDepth();
  for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
    const std::size_t n = std::size_t{1} << (3 * (depth - it.getDepth()));
    if (tree_.isNodeOccupied(*it))
      c.occupied += n;
    else
      c.free += n;
  }
  return c;
}

std::vector<Eigen::Vector3f> OccupancyMapper::occupied_centres() const {
  VoxelSet s(tree_.getResolution());
  if (cfg_.plain) {
    VoxelSet::from_octree(tree_, tree_.getResolution(), s, nullptr);
  } else {  // the occupied-voxel index holds the same voxels (no tree walk, no pruned expansion)
    std::vector<std::uint64_t> keys;
    keys.reserve(counts_.occupied);
    index_.for_each([&](const octomap::OcTreeKey& k) { keys.push_back(VoxelSet::pack(k)); });
    s.assign(std::move(keys));
  }
  return s.centres();
}

std::vector<Eigen::Vector3f> OccupancyMapper::occupied_centres(const Eigen::Vector3f& lo,
                                                               const Eigen::Vector3f& hi) const {
  std::vector<Eigen::Vector3f> out;
  octomap::OcTreeKey klo, khi;
  if (!tree_.coordToKeyChecked(lo.x(), lo.y(), lo.z(), klo) ||
      !tree_.coordToKeyChecked(hi.x(), hi.y(), hi.z(), khi))
    return occupied_centres();
  if (!cfg_.plain) {
    // From the occupied-voxel index (kept from the journal): no tree walk, and the voxels and
    // their order do not depend on how the octree happens to be pruned.
    std::vector<octomap::OcTreeKey> keys;
    index_.keys_in(klo, khi, keys);
    out.reserve(keys.size());
    for (const auto& k : keys) {
      const auto c = tree_.keyToCoord(k);
      out.emplace_back(c.x(), c.y(), c.z());
    }
    return out;
  }
  const double res = tree_.getResolution();
  for (auto it = tree_.begin_leafs_bbx(klo, khi), end = tree_.end_leafs_bbx(); it != end; ++it) {
    if (!tree_.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const auto c = it.getCoordinate();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          out.emplace_back(c.x() - size / 2 + (i + 0.5) * res, c.y() - size / 2 + (j + 0.5) * res,
                           c.z() - size / 2 + (k + 0.5) * res);
  }
  return out;
}

}  // namespace peral::mapping
