#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <tuple>

#include "peral/mapping/occupancy_mapper.hpp"
#include "synthetic_scene.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Scene;

namespace {
// A wall (x in [3, 3.2]) scanned from the origin, rays within +-30 deg azimuth/elevation.
std::vector<Eigen::Vector3f> wall_scan() {
  Scene s;
  s.box({3.1, 0, 0}, {0.2, 6, 6});
  std::vector<Eigen::Vector3f> pts;
  for (int a = -30; a <= 30; ++a)
    for (int e = -30; e <= 30; ++e) {
      const double az = a * M_PI / 180, el = e * M_PI / 180;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      pts.push_back((d * s.cast(Eigen::Vector3d::Zero(), d)).cast<float>());
    }
  return pts;
}

void expect_wall_map(const octomap::OcTree& t) {
  auto* wall = t.search(3.01, 0.0, 0.0);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(t.isNodeOccupied(wall));
  for (double x : {0.5, 1.0, 2.0, 2.7}) {
    auto* n = t.search(x, 0.0, 0.0);
    ASSERT_NE(n, nullptr) << "x=" << x;
    EXPECT_FALSE(t.isNodeOccupied(n)) << "x=" << x;
  }
  EXPECT_EQ(t.search(4.0, 0.0, 0.0), nullptr);  // behind the wall: unknown
}
}  // namespace

MapperConfig all_rays() {
  MapperConfig c;
  c.carve_rays = 0;
  c.carve_range = 20;
  return c;
}

TEST(OccupancyMapper, WallScanOccupiedOnWallFreeBetween) {
  OccupancyMapper m(all_rays());
  const auto r = m.insert(wall_scan(), Eigen::Vector3f::Zero());
  ASSERT_TRUE(r.inserted);
  EXPECT_GT(r.occupied_updates, 500u);
  EXPECT_GT(r.free_updates, 1000u);
  m.finish();
  expect_wall_map(m.tree());
  // All occupied voxels lie on the wall's front face.
  for (const auto& c : m.occupied_centres()) EXPECT_NEAR(c.x(), 3.0, 0.06);
}

TEST(OccupancyMapper, PlainModeAgreesOnWallScan) {
  MapperConfig cfg;
  cfg.plain = true;
  OccupancyMapper m(cfg);
  m.insert(wall_scan(), Eigen::Vector3f::Zero());
  expect_wall_map(m.tree());
}

TEST(OccupancyMapper, BudgetedCarvingCoversTheFreeSpaceOverFrames) {
  MapperConfig cfg;
  cfg.carve_rays = 200;
  OccupancyMapper m(cfg);
  const auto pts = wall_scan();
  const auto r = m.insert(pts, Eigen::Vector3f::Zero());
  EXPECT_LE(r.rays, 200u);
  const std::size_t step = (pts.size() + 199) / 200;
  for (std::size_t f = 1; f < step; ++f) m.insert(pts, Eigen::Vector3f::Zero());  // phase rotates
  // After `step` frames every ray was carved once: free up to carve_range (5 m) minus the margin.
  expect_wall_map(m.tree());
}

TEST(OccupancyMapper, NanPointsAreCountedAndSkipped) {
  auto pts = wall_scan();
  const std::size_t good = pts.size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.emplace_back(nan, 0.f, 0.f);
  pts.emplace_back(1.f, std::numeric_limits<float>::infinity(), 0.f);
  pts.emplace_back(0.f, 0.f, nan);
  OccupancyMapper m(all_rays());
  const auto r = m.insert(pts, Eigen::Vector3f::Zero());
  EXPECT_TRUE(r.inserted);
  EXPECT_EQ(r.non_finite, 3u);
  EXPECT_EQ(r.points, good + 3);
  expect_wall_map(m.tree());
  // A NaN origin drops the whole frame, counted, without touching the map.
  OccupancyMapper m2;
  const auto r2 = m2.insert(pts, Eigen::Vector3f(nan, 0, 0));
  EXPECT_FALSE(r2.inserted);
  EXPECT_EQ(m2.tree().size(), 0u);
}

TEST(OccupancyMapper, MaxRangeBoundsOccupiedAndCarving) {
  MapperConfig cfg = all_rays();
  cfg.max_range = 2.0;
  OccupancyMapper m(cfg);
  const auto r = m.insert(wall_scan(), Eigen::Vector3f::Zero());
  EXPECT_EQ(r.occupied_updates, 0u);
  EXPECT_EQ(r.out_of_range, wall_scan().size());
  EXPECT_EQ(m.voxel_counts().occupied, 0u);
  EXPECT_EQ(m.tree().search(2.5, 0.0, 0.0), nullptr);  // not carved beyond max_range
  ASSERT_NE(m.tree().search(1.5, 0.0, 0.0), nullptr);
}

TEST(OccupancyMapper, RoomScansGiveOnlyFloorAndWallVoxels) {
  Scene s;
  s.room(6, 6, 2.5);
  std::mt19937 rng(7);
  OccupancyMapper m(all_rays());
  for (int i = 0; i < 3; ++i)
    m.insert(s.scan({0.5 * i, 0, 0.3}, 20000, rng), Eigen::Vector3f(0.5f * float(i), 0, 0.3f));
  m.finish();
  std::size_t floor = 0, wall = 0, other = 0;
  for (const auto& c : m.occupied_centres()) {
    if (std::abs(c.z()) < 0.06)
      ++floor;
    else if (std::abs(c.x()) > 2.9 || std::abs(c.y()) > 2.9)
      ++wall;
    else
      ++other;
  }
  EXPECT_GT(floor, 3000u);
  EXPECT_GT(wall, 3000u);
  EXPECT_EQ(other, 0u);
  auto* air = m.tree().search(1.0, 1.0, 0.5);
  ASSERT_NE(air, nullptr);
  EXPECT_FALSE(m.tree().isNodeOccupied(air));
}

namespace {
struct Leaf {
  octomap::OcTreeKey key;
  unsigned depth;
  float log_odds;
  bool operator==(const Leaf& o) const {
    return key == o.key && depth == o.depth && log_odds == o.log_odds;
  }
};
std::vector<Leaf> sorted(std::vector<Leaf> out) {
  std::sort(out.begin(), out.end(), [](const Leaf& a, const Leaf& b) {
    return a.depth != b.depth ? a.depth < b.depth
                              : std::make_tuple(a.key[0], a.key[1], a.key[2]) <
                                    std::make_tuple(b.key[0], b.key[1], b.key[2]);
  });
  return out;
}
std::vector<Leaf> leaves(const octomap::OcTree& t) {
  std::vector<Leaf> out;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it)
    out.push_back({it.getKey(), it.getDepth(), it->getLogOdds()});
  return sorted(std::move(out));
}
std::vector<Leaf> all_nodes(const octomap::OcTree& t) {  // inner nodes too
  std::vector<Leaf> out;
  for (auto it = t.begin_tree(), end = t.end_tree(); it != end; ++it)
    out.push_back({it.getKey(), it.getDepth(), it->getLogOdds()});
  return sorted(std::move(out));
}
octomap::OcTree reference_tree(const MapperConfig& cfg) {
  octomap::OcTree ref(cfg.resolution);
  ref.setProbHit(cfg.prob_hit);
  ref.setProbMiss(cfg.prob_miss);
  ref.setClampingThresMin(cfg.clamp_min);
  ref.setClampingThresMax(cfg.clamp_max);
  return ref;
}
// What the fast path does to a frame with every ray carved (carve_rays = 0), by
// OcTree::updateNode on each distinct hit and carved key; returns the number of hit keys.
std::size_t reference_insert(octomap::OcTree& ref, const MapperConfig& cfg,
                             const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& o) {
  octomap::KeySet hits, carved;
  octomap::KeyRay ray;
  for (const auto& p : pts) {
    const float range = (p - o).norm();
    if (!p.allFinite() || range < cfg.min_range) continue;
    octomap::OcTreeKey k;
    if (range <= cfg.max_range && ref.coordToKeyChecked(p.x(), p.y(), p.z(), k)) hits.insert(k);
    const float len = std::min(range - float(cfg.carve_end_margin),
                               float(std::min(cfg.carve_range, cfg.max_range)));
    if (len <= cfg.resolution) continue;
    const Eigen::Vector3f e = o + (p - o) * (len / range);
    if (ref.computeRayKeys(octomap::point3d(o.x(), o.y(), o.z()),
                           octomap::point3d(e.x(), e.y(), e.z()), ray))
      for (const auto& rk : ray) carved.insert(rk);
  }
  for (const auto& k : hits) ref.updateNode(k, true, true);
  for (const auto& k : carved)
    if (!hits.count(k)) ref.updateNode(k, false, true);
  return hits.size();
}
std::vector<std::uint8_t> binary_data(const octomap::OcTree& t) {
  std::ostringstream os;
  t.writeBinaryData(os);
  const std::string s = os.str();
  return {s.begin(), s.end()};
}
}  // namespace

// The fast path (a level-synchronous descent to the distinct voxels, skipping voxels known to be
// clamped) builds the tree OcTree::updateNode builds from the same distinct hit and carved keys:
// same leaves, depths and log-odds, frame after frame, with pruning in between (pruned leaves get
// expanded again); and finish() (inner values + prune along the touched paths) gives the tree,
// inner nodes and memory of OcTree::updateInnerOccupancy() + prune().
TEST(OccupancyMapper, FastPathBuildsTheTreeUpdateNodeBuilds) {
  Scene s;
  s.lab();
  MapperConfig cfg;
  cfg.carve_rays = 0;  // every ray, so that the reference can recompute the carved keys
  OccupancyMapper m(cfg);
  auto ref = reference_tree(cfg);
  std::mt19937 rng(5);
  std::size_t skips = 0;
  for (int f = 0; f < 12; ++f) {
    const Eigen::Vector3f o(-1.0f + 0.05f * float(f % 4), 0.5f, 0.3f);  // revisits: voxels clamp
    const auto pts = s.scan(o.cast<double>(), 2500, rng, -30, 52, 0.01);
    const auto r = m.insert(pts, o);
    skips += r.clamped_skips;
    const std::size_t hits = reference_insert(ref, cfg, pts, o);
    if (f % 4 == 3) {  // finish() (only the touched paths) = the full walks
      m.finish();
      ref.updateInnerOccupancy();
      ref.prune();
      ASSERT_EQ(m.tree().size(), ref.size()) << "frame " << f;
      ASSERT_TRUE(all_nodes(m.tree()) == all_nodes(ref)) << "frame " << f;
      EXPECT_EQ(m.memory_bytes(), ref.memoryUsage()) << "frame " << f;
    }
    ASSERT_EQ(r.occupied_updates, hits) << "frame " << f;
    if (f % 3 == 2) {
      ASSERT_TRUE(leaves(m.tree()) == leaves(ref)) << "frame " << f;
    }
  }
  EXPECT_GT(skips, 5000u);  // the clamped-voxel shortcut was taken
}

// The same on pruned blocks of every size: a solid 16^3-voxel cube (one depth-12 node once it
// is clamped and pruned) and the free space in front of it are filled until they collapse, then
// random frames hit inside the pruned free blocks, carve through the pruned cube (both get
// expanded down to the voxel), hit it again (clamped: skipped) and hit new voxels beside it,
// with finish() at irregular intervals; the tree equals updateNode's after every frame, and its
// counts, memory and inner nodes equal full walks'.
TEST(OccupancyMapper, FastPathBuildsTheTreeUpdateNodeBuildsOnPrunedBlocks) {
  MapperConfig cfg;
  cfg.carve_rays = 0;
  cfg.carve_range = 20;
  OccupancyMapper m(cfg);
  auto ref = reference_tree(cfg);
  const Eigen::Vector3f o(-0.6f, -0.4f, -0.5f);
  std::vector<Eigen::Vector3f> cube;  // voxel centres of [0.8, 1.6)^3: keys 16-aligned
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 16; ++k)
        cube.emplace_back(0.8f + (float(i) + 0.5f) * 0.05f, 0.8f + (float(j) + 0.5f) * 0.05f,
                          0.8f + (float(k) + 0.5f) * 0.05f);
  for (int f = 0; f < 6; ++f) {
    m.insert(cube, o);
    reference_insert(ref, cfg, cube, o);
  }
  m.finish();
  ref.updateInnerOccupancy();
  ref.prune();
  ASSERT_TRUE(all_nodes(m.tree()) == all_nodes(ref));
  unsigned shallowest = 16;
  for (auto it = m.tree().begin_leafs(), end = m.tree().end_leafs(); it != end; ++it)
    shallowest = std::min(shallowest, it.getDepth());
  EXPECT_LE(shallowest, 12u);  // the cube (and free blocks) collapsed

  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::size_t skips = 0;
  for (int f = 0; f < 24; ++f) {
    std::vector<Eigen::Vector3f> pts;
    for (int n = 0; n < 400; ++n) {
      const Eigen::Vector3f& c = cube[rng() % cube.size()];
      switch (rng() % 4) {
        case 0:  // inside the free space in front of the cube
          pts.push_back(o + (c - o) * (0.3f + 0.5f * u(rng)));
          break;
        case 1:  // behind the cube: the ray carves through it
          pts.push_back(c + (c - o).normalized() * (0.9f + 0.4f * u(rng)));
          break;
        case 2:  // the cube again
          pts.push_back(c);
          break;
        default:  // beside it
          pts.push_back(c + Eigen::Vector3f(0.85f, 0.1f * u(rng), 0.0f));
      }
    }
    const auto r = m.insert(pts, o);
    skips += r.clamped_skips;
    const std::size_t hits = reference_insert(ref, cfg, pts, o);
    ASSERT_EQ(r.occupied_updates, hits) << "frame " << f;
    ASSERT_TRUE(leaves(m.tree()) == leaves(ref)) << "frame " << f;
    ASSERT_EQ(m.tree().size(), ref.size()) << "frame " << f;
    const auto walked = m.count_voxels(), kept = m.voxel_counts();
    ASSERT_EQ(kept.occupied, walked.occupied) << "frame " << f;
    ASSERT_EQ(kept.free, walked.free) << "frame " << f;
    if (rng() % 3 == 0) {
      m.finish();
      ref.updateInnerOccupancy();
      ref.prune();
      ASSERT_TRUE(all_nodes(m.tree()) == all_nodes(ref)) << "frame " << f;
      ASSERT_EQ(m.memory_bytes(), ref.memoryUsage()) << "frame " << f;
      ASSERT_EQ(m.write_binary_data(), binary_data(ref)) << "frame " << f;
    }
  }
  EXPECT_GT(skips, 1000u);
}

// write_binary_data() (the map/octomap payload, unchanged subtrees copied from the previous
// call) gives writeBinaryData's bytes whenever it is called: after every frame, after several
// frames and finish() calls without it, with seen-through clearing (voxels set free) and the
// budgeted carving, on an empty map and in plain mode.
TEST(OccupancyMapper, BinaryDataEqualsWriteBinaryDataWheneverAsked) {
  Scene s;
  s.lab();
  std::mt19937 rng(11);
  for (const bool plain : {false, true}) {
    MapperConfig cfg;
    cfg.plain = plain;
    cfg.see_through = !plain;
    cfg.max_range = plain ? 4.0 : cfg.max_range;  // (insertPointCloud is slow at long range)
    OccupancyMapper m(cfg);
    EXPECT_EQ(m.write_binary_data(), binary_data(m.tree()));  // empty map: no bytes
    std::size_t asked = 0, bytes = 0;
    for (int f = 0; f < (plain ? 4 : 40); ++f) {
      const Eigen::Vector3f o(-1.5f + 0.1f * float(f % 12), 0.3f * float(f % 3), 0.3f);
      m.insert(s.scan(o.cast<double>(), plain ? 500 : 3000, rng, -30, 52, 0.01), o);
      if (rng() % 4 == 0) m.finish();  // a finish without a reader
      if (f < 6 || rng() % 3 == 0) {
        const auto& got = m.write_binary_data();
        m.finish();  // (write_binary_data() finished the tree already: nothing changes)
        ASSERT_EQ(got, binary_data(m.tree())) << (plain ? "plain, " : "") << "frame " << f;
        ++asked;
        bytes = got.size();
      }
    }
    EXPECT_GE(asked, 4u);
    EXPECT_GT(bytes, 1000u);
  }
}
