// Free space that clears: a person who stood in front of the robot and left must be gone from
// the map within 3 s (30 MID360 frames) of being seen through, at 2 m and at 6 m, while the
// walls and the floor stay. The sensor is the simulator's MID360 scan pattern cast against a
// synthetic hall, static at 0.3 m above the floor, 10 frames per second.
//
// see_through clears only voxels not hit for see_through_after (1 s; stale): the person's
// voxels go stale 1 s after they left. So what the tests judge changed from "every voxel a
// return saw through is gone 3 s later" (the full rule, which cleared them in that same frame)
// to the stricter "every voxel a return sees through at least see_through_after after the
// person's last frame is gone in that very frame", and nothing (2 m) / <= 3 % (6 m) is left 3 s
// + see_through_after after they left. The oracle is the same.
#include <gtest/gtest.h>

#include <deque>

#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/see_through_bound.hpp"
#include "peral/mapping/see_through_walker.hpp"
#include "peral/sim/mid360_model.hpp"
#include "synthetic_scene.hpp"
#include "trajectory_frames.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Scene;

namespace {

struct Hall {
  Scene empty, with_person;
  Eigen::Vector3d person;  ///< centre of the person box
  explicit Hall(double distance) : person(distance, 0.0, 0.85) {
    for (Scene* s : {&empty, &with_person}) {
      s->room(2 * distance + 6, 10, 3);                       // wall 3 m behind the person
      s->box({0, 0, 3.05}, {2 * distance + 6.4, 10.4, 0.1});  // ceiling: every ray returns
    }
    with_person.box(person, {0.3, 0.5, 1.7});
  }
};

class Sensor {
 public:
  std::vector<Eigen::Vector3f> frame(const Scene& s) {
    const auto n = static_cast<std::size_t>(model_.points_per_frame());
    dirs_.resize(n);
    model_.directions(k_, n, dirs_.data());
    k_ += n;
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(n);
    for (const auto& d : dirs_) {
      const double t = s.cast(origin(), d.cast<double>());
      if (t < 40) pts.push_back((origin() + d.cast<double>() * (t + noise_(rng_))).cast<float>());
    }
    return pts;
  }
  static Eigen::Vector3d origin() { return {0.0, 0.0, 0.3}; }

 private:
  peral::sim::Mid360Model model_;
  std::uint64_t k_{0};
  std::vector<Eigen::Vector3f> dirs_;
  std::mt19937 rng_{5};
  std::normal_distribution<double> noise_{0.0, 0.02};
};

struct Outcome {
  std::size_t person_before{0}, person_after{0};  ///< occupied voxels of the person
  std::size_t static_before{0}, static_after{0};  ///< all others (walls, floor, ceiling)
  std::size_t seen_through{0};  ///< person voxels a return crossed with free space behind
  std::size_t late{0};          ///< still occupied in the frame of the first such return once stale
};

// Independent of the mapper's walk (exact geometry): did the segment o -> p cross the central
// 80 % of the voxel cube [c - h, c + h] and then leave the person's box (2 voxels of slack)
// above the floor voxels, farther than the carving margin plus two voxels short of p? Then free
// voxels lie between the crossed voxel and the surface the ray hit: it was seen through.
bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
          const Eigen::Vector3d& h, double& t0, double& t1) {
  t0 = 0, t1 = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a] - c[a]) > h[a]) return false;
      continue;
    }
    double ta = (c[a] - h[a] - o[a]) / d[a], tb = (c[a] + h[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

std::size_t occupied_near(const OccupancyMapper& m, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& half) {
  std::size_t n = 0;
  for (const auto& p : m.occupied_centres())
    if (((p.cast<double>() - c).cwiseAbs() - half).maxCoeff() <= 0) ++n;
  return n;
}

// 3 s with the person standing there (frames at 0.0 .. 2.9 s), then `after` frames without
// (3.0 s on). `stale_after`: MapperConfig::see_through_after.
Outcome run(double distance, bool see_through, int after = 30, double stale_after = 1.0) {
  Hall hall(distance);
  Sensor sensor;
  MapperConfig cfg;
  cfg.see_through = see_through;
  cfg.see_through_after = stale_after;
  OccupancyMapper m(cfg);
  const Eigen::Vector3f o = Sensor::origin().cast<float>();
  for (int i = 0; i < 30; ++i) m.insert(sensor.frame(hall.with_person), o, 0.1 * i);
  const double last_hit = 0.1 * 29;  // [s] no voxel of the person was hit later
  // The person's voxels (two voxels of slack around, the floor under them excluded), and
  // everything else (walls, floor).
  const Eigen::Vector3d centre(hall.person.x(), hall.person.y(), 0.95),
      half(0.15 + 0.1, 0.25 + 0.1, 0.85);
  Outcome r;
  std::vector<Eigen::Vector3d> person;
  for (const auto& p : m.occupied_centres())
    if (((p.cast<double>() - centre).cwiseAbs() - half).maxCoeff() <= 0)
      person.push_back(p.cast<double>());
  r.person_before = person.size();
  r.static_before = m.voxel_counts().occupied - r.person_before;
  const double res = cfg.resolution, after_margin = cfg.carve_end_margin + 2 * res;
  const Eigen::Vector3d od = Sensor::origin();
  // Frame of the first return that saw it through when it was stale (see_through_after or more
  // after its last hit); with the full rule (< 0), of the first return that saw it through.
  std::vector<int> first(person.size(), -1);
  std::vector<bool> seen(person.size(), false);  // a return saw it through (stale or not)
  for (int i = 0; i < after; ++i) {
    const auto pts = sensor.frame(hall.empty);
    const double stamp = 3.0 + 0.1 * i;
    m.insert(pts, o, stamp);
    const bool stale = stale_after < 0 || last_hit + stale_after <= stamp;  // (as the mapper)
    for (const auto& pf : pts) {
      const Eigen::Vector3d d = pf.cast<double>() - od;
      double b0, b1;
      if (!slab(od, d, centre, half + Eigen::Vector3d::Constant(2 * res), b0, b1)) continue;
      const Eigen::Vector3d exit = od + d * b1;
      if (exit.z() < 2 * res || (1 - b1) * d.norm() < after_margin) continue;
      for (std::size_t v = 0; v < person.size(); ++v) {
        double t0, t1;
        if ((first[v] < 0 || !seen[v]) &&
            slab(od, d, person[v], Eigen::Vector3d::Constant(0.4 * res), t0, t1)) {
          seen[v] = true;
          if (first[v] < 0 && stale) first[v] = i;
        }
      }
    }
    for (std::size_t v = 0; v < person.size(); ++v) {
      if (first[v] != i) continue;  // judged in the frame it was seen through
      const auto* n = m.tree().search(person[v].x(), person[v].y(), person[v].z());
      if (n && m.tree().isNodeOccupied(n)) ++r.late;
    }
  }
  for (std::size_t v = 0; v < person.size(); ++v)
    if (seen[v]) ++r.seen_through;
  r.person_after = occupied_near(m, centre, half);
  r.static_after = m.voxel_counts().occupied - r.person_after;
  return r;
}

}  // namespace

// (3 s + see_through_after = 40 frames after they left)
TEST(SeeThrough, PersonAt2mIsGoneWithin3s) {
  const auto r = run(2.0, true, 40);
  EXPECT_GT(r.person_before, 300u);
  EXPECT_EQ(r.late, 0u) << r.seen_through << " of " << r.person_before << " seen through";
  EXPECT_EQ(r.person_after, 0u) << r.person_before << " voxels of the person before";
  EXPECT_GT(double(r.static_after), 0.98 * double(r.static_before));  // walls and floor stay
}

// At 6 m a 5 cm voxel (0.48 deg) gets ~2 MID360 returns per second: after 3 s a few voxels have
// not been crossed by any return yet, and nothing can clear those. Every voxel a return sees
// through once it is stale is gone in that frame, and all but <= 3 % of the person is gone 3 s +
// see_through_after after they left (50 frames).
TEST(SeeThrough, PersonAt6mIsGoneWithin3sOfBeingSeenThrough) {
  const auto r = run(6.0, true, 50);
  EXPECT_GT(r.person_before, 300u);
  EXPECT_EQ(r.late, 0u) << r.seen_through << " of " << r.person_before << " seen through";
  EXPECT_GE(double(r.seen_through), 0.97 * double(r.person_before));
  EXPECT_LE(double(r.person_after), 0.03 * double(r.person_before))
      << r.person_before << " voxels before";
  EXPECT_GT(double(r.static_after), 0.98 * double(r.static_before));
}

TEST(SeeThrough, WithoutItTheBudgetedCarvingLeavesThePersonBehind) {
  // What the issue measured: 200 carving rays per frame to 4 m clear little at 2 m, nothing at 6 m.
  const auto near = run(2.0, false, 30, -1.0), far = run(6.0, false, 30, -1.0);
  EXPECT_GT(near.person_after, near.person_before / 4);
  EXPECT_EQ(far.person_after, far.person_before);
  EXPECT_EQ(far.late, far.seen_through);  // what the walk clears, returns did see through
  EXPECT_GT(far.seen_through, far.person_before / 2);
}

namespace {

// Every ray of `pts` walked through the map's occupied voxels by the fast walk and by stepping
// every voxel: the same seen-through keys, in the same order. Returns the rays that saw
// something through.
std::size_t expect_walks_equal(const OccupancyMapper& m, const std::vector<Eigen::Vector3f>& pts,
                               const Eigen::Vector3f& o, const char* what, int frame) {
  const auto& cfg = m.config();
  SeeThroughWalker fast(m.occupied_index(), cfg.resolution),
      full(m.occupied_index(), cfg.resolution, true);
  const float margin = static_cast<float>(cfg.carve_end_margin);
  std::vector<std::uint64_t> a, b;
  std::size_t productive = 0, differ = 0;
  for (const auto& p : pts) {
    const float range = (p - o).norm();
    const Eigen::Vector3f e = range > 12.0f ? Eigen::Vector3f(o + (p - o) * (12.0f / range)) : p;
    a.clear(), b.clear();
    fast.walk(o, e, margin, a);
    full.walk(o, e, margin, b);
    if (a != b) ++differ;
    if (!b.empty()) ++productive;
  }
  EXPECT_EQ(differ, 0u) << what << " frame " << frame << ": rays whose walks differ";
  return productive;
}

}  // namespace

// The block skips of the walk are exact: on a real drive through the tactical hall (the map as
// it is built, with seen-through clearing on) and on the person scenes, every ray reports what
// stepping every voxel reports.
TEST(SeeThrough, FastWalkEqualsSteppingEveryVoxelOnARealDrive) {
  peral::mapping::testing::TrajectoryFrames drive("tactical", 1);
  MapperConfig cfg;
  cfg.see_through = true;
  OccupancyMapper m(cfg);
  std::size_t productive = 0, rays = 0;
  for (int i = 0; i < 200; ++i) {
    const auto& f = drive.next();
    if (i % 20 == 19) {  // the next frame's rays against the map so far
      productive += expect_walks_equal(m, f.pts, f.origin, "tactical", i);
      rays += f.pts.size();
    }
    m.insert(f.pts, f.origin);
  }
  EXPECT_GT(rays, 100000u);
  EXPECT_GT(productive, 100u);  // (the comparison saw rays that do clear something)
}

TEST(SeeThrough, FastWalkEqualsSteppingEveryVoxelOnThePersonScenes) {
  for (const double distance : {2.0, 6.0}) {
    Hall hall(distance);
    Sensor sensor;
    MapperConfig cfg;
    cfg.see_through = true;
    OccupancyMapper m(cfg);
    const Eigen::Vector3f o = Sensor::origin().cast<float>();
    std::size_t productive = 0;
    for (int i = 0; i < 40; ++i) {
      const auto pts = sensor.frame(i < 30 ? hall.with_person : hall.empty);
      if (i >= 28) productive += expect_walks_equal(m, pts, o, "person", i);
      m.insert(pts, o);
    }
    EXPECT_GT(productive, 50u) << distance << " m";
  }
}

namespace {

// Mappers `a` and `b` clear the same voxels in every frame (same journal of flips) and end with
// the same map, on a real drive (15 s of the tactical hall: the bound rebuilt as the robot
// moves) and on the person scenes. Returns the voxels cleared.
std::size_t expect_same_clearing(const MapperConfig& ca, const MapperConfig& cb) {
  auto same = [](OccupancyMapper& a, OccupancyMapper& b, const std::vector<Eigen::Vector3f>& pts,
                 const Eigen::Vector3f& o, double t, int i, std::size_t& cleared) {
    const auto ja0 = a.change_cursor(), jb0 = b.change_cursor();
    const auto ra = a.insert(pts, o, t), rb = b.insert(pts, o, t);
    ASSERT_EQ(ra.seen_through, rb.seen_through) << "frame " << i;
    const auto ja = a.changes_since(ja0), jb = b.changes_since(jb0);
    ASSERT_EQ(ja.changes.size(), jb.changes.size()) << "frame " << i;
    for (std::size_t k = 0; k < ja.changes.size(); ++k) {
      ASSERT_EQ(ja.changes[k].key, jb.changes[k].key) << "frame " << i;
      ASSERT_EQ(ja.changes[k].to, jb.changes[k].to) << "frame " << i;
    }
    cleared += ra.seen_through;
  };
  std::size_t total = 0;
  {
    OccupancyMapper a(ca), b(cb);
    peral::mapping::testing::TrajectoryFrames drive("tactical", 1);
    std::size_t cleared = 0;
    for (int i = 0; i < 150; ++i) {
      const auto& f = drive.next();
      same(a, b, f.pts, f.origin, f.t, i, cleared);
      if (::testing::Test::HasFatalFailure()) return total;
    }
    EXPECT_GT(cleared, 300u);
    EXPECT_GT(drive.distance(), 5.0);
    EXPECT_EQ(a.write_binary_data(), b.write_binary_data());
    total += cleared;
  }
  for (const double distance : {2.0, 6.0}) {
    Hall hall(distance);
    Sensor sa;
    OccupancyMapper a(ca), b(cb);
    const Eigen::Vector3f o = Sensor::origin().cast<float>();
    std::size_t cleared = 0;
    for (int i = 0; i < 50; ++i) {
      const auto pts = sa.frame(i < 30 ? hall.with_person : hall.empty);
      same(a, b, pts, o, 0.1 * i, i, cleared);
      if (::testing::Test::HasFatalFailure()) return total;
    }
    EXPECT_GT(cleared, 300u) << distance << " m";
    EXPECT_EQ(a.write_binary_data(), b.write_binary_data()) << distance << " m";
    total += cleared;
  }
  return total;
}

MapperConfig see_through(double after, bool bound = true) {
  MapperConfig cfg;
  cfg.see_through = true;
  cfg.see_through_after = after;
  cfg.see_through_bound = bound;
  return cfg;
}

}  // namespace

// The walk started at the bound, rays skipped where it says nothing can be seen through: the
// same voxels cleared as walking every ray from the sensor, with the full rule (every occupied
// voxel a candidate: the bound holds them all, this frame's hits added from the journal) and
// with the stale rule (the bound holds only the stale voxels, the walk runs on all of them).
TEST(SeeThrough, BoundedWalkClearsExactlyWhatTheFullWalkClears) {
  expect_same_clearing(see_through(-1.0), see_through(-1.0, false));
  if (HasFatalFailure()) return;
  expect_same_clearing(see_through(1.0), see_through(1.0, false));
}

// see_through_after = 0: every occupied voxel is stale once this frame's hits are in (its own
// hits are never cleared either way), so the stale bookkeeping (last hits, aging by the stamps,
// the stale bits and the bound over them) must give the full rule's result exactly.
TEST(SeeThrough, StaleRuleWithoutDelayIsTheFullRule) {
  expect_same_clearing(see_through(0.0), see_through(-1.0));
}

// A static world: the full rule clears grazing and edge voxels of the surfaces in view (and they
// are hit again: churn); with see_through_after only those not hit for 1 s can go. Measured on 30
// s of the tactical drive: ~241k voxels cleared by the full rule, ~142k by the stale rule (not
// "almost nothing": floors and walls seen obliquely get < 1 return per voxel per second, go
// stale, and grazing rays see through them). Also: no voxel hit within the last second is a
// candidate, and every candidate is occupied.
TEST(SeeThrough, StaleRuleClearsLessOfAStaticWorld) {
  auto cleared = [](double after) {
    OccupancyMapper m(see_through(after));
    peral::mapping::testing::TrajectoryFrames drive("tactical", 1);
    std::size_t n = 0;
    std::deque<std::pair<double, std::vector<octomap::OcTreeKey>>> recent;  // hits of the last 1 s
    for (int i = 0; i < 300; ++i) {
      const auto& f = drive.next();
      n += m.insert(f.pts, f.origin, f.t).seen_through;
      if (after < 0) continue;
      recent.emplace_back(f.t, std::vector<octomap::OcTreeKey>{});
      for (const auto& p : f.pts) {
        octomap::OcTreeKey k;
        const float range = (p - f.origin).norm();
        if (range >= 0.15f && range <= 12.0f && m.tree().coordToKeyChecked(p.x(), p.y(), p.z(), k))
          recent.back().second.push_back(k);
      }
      while (!(recent.front().first + after > f.t)) recent.pop_front();
      if (i % 50 != 49) continue;
      std::size_t candidates = 0, fresh = 0, not_occupied = 0;
      m.see_through_candidates().for_each([&](const octomap::OcTreeKey& k) {
        ++candidates;
        if (!m.occupied_index().contains(k)) ++not_occupied;
      });
      for (const auto& [t, keys] : recent)
        for (const auto& k : keys) fresh += m.see_through_candidates().contains(k) ? 1 : 0;
      EXPECT_GT(candidates, 1000u) << "frame " << i;
      EXPECT_EQ(fresh, 0u) << "frame " << i << ": hits of the last second that are stale";
      EXPECT_EQ(not_occupied, 0u) << "frame " << i;
    }
    return n;
  };
  const std::size_t full = cleared(-1.0), stale = cleared(1.0);
  std::printf("tactical, 30 s: cleared %zu voxels (full rule), %zu (stale after 1 s)\n", full,
              stale);
  EXPECT_GT(full, 100000u);
  EXPECT_LT(double(stale), 0.7 * double(full));
}

// The bound itself: for voxels all around the reference (across cube faces and edges, near and
// far), rays from anywhere in the slack box through any point of a voxel enter it no closer
// than the bound says, for the voxels of the rebuild and for those added after it.
TEST(SeeThroughBound, NoVoxelIsEnteredBeforeTheBound) {
  const double res = 0.05;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Eigen::Vector3d ref(0.31, -0.27, 0.17);
  auto key_of = [&](const Eigen::Vector3d& p) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(std::floor(p.x() / res) + 32768),
                              static_cast<octomap::key_type>(std::floor(p.y() / res) + 32768),
                              static_cast<octomap::key_type>(std::floor(p.z() / res) + 32768));
  };
  auto centre = [&](const octomap::OcTreeKey& k) {
    return Eigen::Vector3d((k[0] - 32768 + 0.5) * res, (k[1] - 32768 + 0.5) * res,
                           (k[2] - 32768 + 0.5) * res);
  };
  std::vector<octomap::OcTreeKey> before, after;
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d dir(uni(rng), uni(rng), uni(rng));
    if (i % 3 == 0) dir[i % 2] = std::copysign(std::abs(dir[2]), dir[i % 2]);  // face edges
    if (i % 7 == 0)
      dir = Eigen::Vector3d(std::copysign(1.0, dir.x()), std::copysign(1.0, dir.y()),
                            std::copysign(1.0, dir.z()));  // cube corners
    const double r = 0.25 + 8.0 * std::abs(uni(rng));
    (i % 4 == 0 ? after : before).push_back(key_of(ref + dir.normalized() * r));
  }
  OccupiedIndex index;
  for (const auto& k : before) index.set(k, true);
  SeeThroughBound::Config bc;
  bc.resolution = res;
  SeeThroughBound bound(bc);
  bound.rebuild(index, ref);
  for (const auto& k : after) bound.add(k);
  std::size_t rays = 0, tight = 0;
  for (int j = 0; j < 20; ++j) {
    const Eigen::Vector3d o =
        ref + Eigen::Vector3d(bc.slack * uni(rng), bc.slack * uni(rng), bc.slack_z * uni(rng));
    ASSERT_TRUE(bound.covers(o));
    for (const auto* keys : {&before, &after})
      for (const auto& k : *keys) {
        const Eigen::Vector3d c = centre(k);
        const Eigen::Vector3d x = c + 0.5 * res * Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
        const Eigen::Vector3d u = (x - o).normalized();
        double t0, t1;  // where the ray o + t u enters the voxel (slab test, t in metres)
        if (!slab(o, u * 100.0, c, Eigen::Vector3d::Constant(0.5 * res), t0, t1)) continue;
        const double entry = t0 * 100.0, lb = bound.lower_bound(o, u);
        ++rays;
        ASSERT_LE(lb, entry) << "voxel at " << c.transpose() << " from " << o.transpose();
      }
  }
  EXPECT_GT(rays, 50000u);
  EXPECT_FALSE(bound.covers(ref + Eigen::Vector3d(0, 0, 2 * bc.slack_z)));
  // Not just 0: a wall 3 m away, seen head-on from within the slack box, is bounded within
  // 10 cm of where the rays reach it.
  OccupiedIndex wall;
  for (double y = -1.0; y < 1.0; y += res)
    for (double z = -1.0; z < 1.0; z += res) wall.set(key_of(Eigen::Vector3d(3.01, y, z)), true);
  bound.rebuild(wall, ref);
  for (int j = 0; j < 200; ++j) {
    const Eigen::Vector3d o =
        ref + Eigen::Vector3d(bc.slack * uni(rng), bc.slack * uni(rng), bc.slack_z * uni(rng));
    const Eigen::Vector3d u =
        (Eigen::Vector3d(3.0, 0.3 * uni(rng), 0.3 * uni(rng)) - o).normalized();
    const double lb = bound.lower_bound(o, u), reach = (3.0 - o.x()) / u.x();
    EXPECT_LE(lb, reach);
    if (lb > reach - 0.1) ++tight;
  }
  EXPECT_GT(tight, 190u);
}
