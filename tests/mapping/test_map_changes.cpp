// Incremental map bookkeeping: voxel counts, memory, the occupancy-flip journal and the
// completeness tracker must equal what a full walk of the tree gives, at every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "peral/mapping/completeness_evaluator.hpp"
#include "peral/mapping/completeness_tracker.hpp"
#include "peral/mapping/morton.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "synthetic_scene.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Scene;

namespace {

// A lab scanned along a line, with a box that is there for the first frames and then gone
// (occupied voxels flip back to free), pruning in between (pruned leaves get expanded again).
struct Sequence {
  Scene with, without;
  std::mt19937 rng{3};
  Sequence() {
    with.lab();
    without.lab();
    with.box({0.5, 1.0, 0.6}, {0.4, 0.4, 1.2});
  }
  std::pair<std::vector<Eigen::Vector3f>, Eigen::Vector3f> frame(int i) {
    const Eigen::Vector3d o(-1.0 + 0.1 * i, -0.5, 0.3);
    return {(i < 6 ? with : without).scan(o, 8000, rng, -20, 52, 0.01), o.cast<float>()};
  }
};

MapperConfig dense_carving() {
  MapperConfig c;
  c.carve_rays = 0;
  c.carve_range = 8;
  return c;
}

}  // namespace

TEST(MapChanges, CountsAndMemoryEqualAFullWalk) {
  Sequence seq;
  OccupancyMapper m(dense_carving());
  for (int i = 0; i < 14; ++i) {
    auto [pts, o] = seq.frame(i);
    m.insert(pts, o);
    if (i % 4 == 3) m.finish();  // prune: later updates expand pruned leaves
    const auto walked = m.count_voxels();
    EXPECT_EQ(m.voxel_counts().occupied, walked.occupied) << "frame " << i;
    EXPECT_EQ(m.voxel_counts().free, walked.free) << "frame " << i;
    EXPECT_EQ(m.memory_bytes(), m.tree().memoryUsage()) << "frame " << i;
  }
  EXPECT_GT(m.voxel_counts().occupied, 5000u);
}

TEST(MapChanges, JournalReplaysToTheOccupiedSet) {
  Sequence seq;
  OccupancyMapper m(dense_carving());
  std::set<std::uint64_t> occ;
  std::uint64_t cursor = 0;
  std::size_t cleared = 0;
  for (int i = 0; i < 14; ++i) {
    auto [pts, o] = seq.frame(i);
    m.insert(pts, o);
    const auto b = m.changes_since(cursor);
    ASSERT_TRUE(b.complete);
    for (const auto& c : b.changes) {
      if (c.occupied())
        EXPECT_TRUE(occ.insert(VoxelSet::pack(c.key)).second);
      else {
        EXPECT_EQ(occ.erase(VoxelSet::pack(c.key)), 1u);
        ++cleared;
      }
    }
    cursor = b.next;
  }
  EXPECT_GT(cleared, 0u);  // the box's voxels were carved away
  VoxelSet walked;
  ASSERT_TRUE(VoxelSet::from_octree(m.tree(), m.tree().getResolution(), walked, nullptr));
  EXPECT_EQ(std::vector<std::uint64_t>(occ.begin(), occ.end()), walked.keys());
  EXPECT_TRUE(m.changes_since(cursor).changes.empty());
}

TEST(MapChanges, ReaderThatFellBehindIsToldToRebuild) {
  Sequence seq;
  MapperConfig cfg = dense_carving();
  cfg.change_log_capacity = 100;
  OccupancyMapper m(cfg);
  for (int i = 0; i < 3; ++i) {
    auto [pts, o] = seq.frame(i);
    m.insert(pts, o);
  }
  const auto b = m.changes_since(0);
  EXPECT_FALSE(b.complete);
  EXPECT_EQ(b.next, m.change_cursor());
  EXPECT_GT(m.change_cursor(), 100u);
  MapperConfig plain;
  plain.plain = true;
  EXPECT_FALSE(OccupancyMapper(plain).changes_since(0).complete);  // plain mode records nothing
}

TEST(MapChanges, TrackerEqualsTheFullEvaluatorAtMapAndCoarserResolution) {
  Scene ref_scene;
  ref_scene.lab();
  std::mt19937 rng(9);
  std::vector<Eigen::Vector3f> ref_pts;
  for (int s = 0; s < 4; ++s) {
    const auto p = ref_scene.scan({-3.0 + 2.0 * s, 0.0, 1.2}, 40000, rng, -60, 60, 0.0);
    ref_pts.insert(ref_pts.end(), p.begin(), p.end());
  }
  for (double res : {0.05, 0.1}) {
    CompletenessConfig cc;
    cc.near_ground_max = 0.3;
    CompletenessEvaluator full(VoxelSet::from_points(ref_pts, res), cc);
    CompletenessTracker inc(VoxelSet::from_points(ref_pts, res), 0.05, cc);
    std::uint64_t cursor = 0;
    Sequence s2;
    OccupancyMapper mm(dense_carving());
    for (int i = 0; i < 14; ++i) {
      auto [pts, o] = s2.frame(i);
      mm.insert(pts, o);
      if (i == 7) mm.finish();
      const auto b = mm.changes_since(cursor);
      inc.apply(b.changes);
      cursor = b.next;
      const auto a = full.evaluate(mm.tree()), c = inc.result();
      ASSERT_TRUE(a.ok && c.ok);
      EXPECT_EQ(a.matched_voxels, c.matched_voxels) << "res " << res << " frame " << i;
      EXPECT_EQ(a.matched_near_ground, c.matched_near_ground) << "res " << res << " frame " << i;
      EXPECT_EQ(a.reference_near_ground, c.reference_near_ground);
      EXPECT_DOUBLE_EQ(a.completeness, c.completeness);
    }
    EXPECT_GT(inc.result().completeness, 0.2);
    CompletenessTracker rebuilt(VoxelSet::from_points(ref_pts, res), 0.05, cc);
    rebuilt.rebuild(mm.tree());
    EXPECT_EQ(rebuilt.result().matched_voxels, inc.result().matched_voxels);
  }
  CompletenessTracker finer(VoxelSet::from_points(ref_pts, 0.02), 0.05, {});
  EXPECT_FALSE(finer.result().ok);
  EXPECT_NE(finer.result().error.find("finer"), std::string::npos);
}

// The detector's input: occupied voxels in a box, from the index, must be exactly the occupied
// voxels a tree walk finds in the box's key range, in the octree's depth-first (Morton) order,
// and must not change when the tree is pruned; so must all occupied voxels (map saves).
TEST(MapChanges, OccupiedCentresInABoxEqualATreeWalkWhetherPrunedOrNot) {
  Sequence seq;
  OccupancyMapper m(dense_carving());
  const Eigen::Vector3f lo(-1.3f, -2.1f, -0.2f), hi(2.2f, 1.7f, 1.1f);
  octomap::OcTreeKey klo, khi;
  ASSERT_TRUE(m.tree().coordToKeyChecked(lo.x(), lo.y(), lo.z(), klo));
  ASSERT_TRUE(m.tree().coordToKeyChecked(hi.x(), hi.y(), hi.z(), khi));
  std::size_t checked = 0, pruned_occupied = 0;
  auto check = [&](const std::string& what) {
    const auto before = m.occupied_centres(lo, hi);
    m.finish();
    EXPECT_EQ(m.occupied_centres(lo, hi), before) << what << ": pruning changed the result";
    // Walk: every occupied leaf, expanded to map-resolution keys, filtered to the key box.
    std::vector<std::pair<std::uint64_t, Eigen::Vector3f>> walked;
    const unsigned depth = m.tree().getTreeDepth();
    for (auto it = m.tree().begin_leafs(), end = m.tree().end_leafs(); it != end; ++it) {
      if (!m.tree().isNodeOccupied(*it)) continue;
      const int n = 1 << (depth - it.getDepth());
      pruned_occupied += n > 1;
      const auto k0 = it.getIndexKey();
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
          for (int c = 0; c < n; ++c) {
            using K = octomap::key_type;
            const octomap::OcTreeKey k(K(k0[0] + a), K(k0[1] + b), K(k0[2] + c));
            bool in = true;
            for (int ax = 0; ax < 3; ++ax) in = in && k[ax] >= klo[ax] && k[ax] <= khi[ax];
            if (!in) continue;
            const auto p = m.tree().keyToCoord(k);
            walked.push_back({morton::encode(k), Eigen::Vector3f(p.x(), p.y(), p.z())});
          }
    }
    std::sort(walked.begin(), walked.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    ASSERT_EQ(before.size(), walked.size()) << what;
    for (std::size_t j = 0; j < walked.size(); ++j)
      ASSERT_EQ(before[j], walked[j].second) << what << " voxel " << j;
    checked += walked.size();
    // All of them (what map saves write), from the index: the tree walk's voxels, same order.
    VoxelSet all;
    ASSERT_TRUE(VoxelSet::from_octree(m.tree(), m.tree().getResolution(), all, nullptr));
    EXPECT_EQ(m.occupied_centres(), all.centres()) << what;
  };
  for (int i = 0; i < 8; ++i) {
    auto [pts, o] = seq.frame(i);
    m.insert(pts, o);
    if (i % 3 == 2) check("frame " + std::to_string(i));
  }
  // A solid block hit until clamped prunes into large occupied leaves, cut by the box's edge.
  std::vector<Eigen::Vector3f> block;
  for (float x = 1.6f; x < 2.8f; x += 0.05f)
    for (float y = -0.4f; y < 0.4f; y += 0.05f)
      for (float z = 0.0f; z < 0.8f; z += 0.05f)
        block.emplace_back(x + 0.025f, y + 0.025f, z + 0.025f);
  for (int i = 0; i < 8; ++i) m.insert(block, Eigen::Vector3f(-3.0f, 0.0f, 0.4f));
  check("solid block");
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(pruned_occupied, 10u);  // the walk did expand pruned leaves
}

// VoxelSet::assign sorts by radix (48-bit keys) and falls back to std::sort for wider values.
TEST(MapChanges, VoxelSetAssignSortsAndDeduplicates) {
  std::mt19937_64 rng(9);
  for (const std::uint64_t mask : {(std::uint64_t{1} << 48) - 1, ~std::uint64_t{0}}) {
    std::vector<std::uint64_t> keys;
    for (int i = 0; i < 50000; ++i)
      keys.push_back(rng() & mask & (i % 3 ? ~std::uint64_t{0} : 0xfff));  // many repeats
    std::vector<std::uint64_t> expect = keys;
    std::sort(expect.begin(), expect.end());
    expect.erase(std::unique(expect.begin(), expect.end()), expect.end());
    VoxelSet s(0.1);
    s.assign(keys);
    EXPECT_EQ(s.keys(), expect);
  }
}
