// Component level: the mapping plugin in the lockstep harness, fed synthetic registered clouds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <tuple>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/mapping/map_files.hpp"
#include "peral/pointcloud.hpp"
#include "synthetic_scene.hpp"

using namespace peral;
using peral::mapping::testing::Scene;
namespace fs = std::filesystem;

namespace {

double counter(const msg::Diagnostics& d, const std::string& name) {
  for (const auto& c : d.counters())
    if (c.name() == name) return c.value();
  return -1;
}

nav_msgs::msg::Odometry odom_at(Time t, const Eigen::Vector3d& p) {
  nav_msgs::msg::Odometry o;
  o.header(make_header(t, "world"));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  o.pose().pose(to_msg(T));
  return o;
}

sensor_msgs::msg::PointCloud2 cloud_at(Time t, const std::vector<Eigen::Vector3f>& pts,
                                       const std::string& frame = "world") {
  std::vector<PointXYZIT> v;
  for (const auto& p : pts) v.push_back({p.x(), p.y(), p.z(), 1.f, 0.f});
  const auto m = to_msg(t);
  return make_cloud(v, frame, m.sec(), m.nanosec());
}

struct Tmp {
  fs::path dir =
      fs::temp_directory_path() / ("peral_mapcomp_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Tmp() { fs::create_directories(dir); }
  ~Tmp() { fs::remove_all(dir); }
  std::string operator()(const std::string& f) const { return (dir / f).string(); }
};

// Feed `frames` scans of `scene` cycling through `views`, one per 0.1 s, odom first.
void feed(peral::testing::Harness& h, const Scene& scene, const std::vector<Eigen::Vector3d>& views,
          int frames, std::mt19937& rng, int rays = 20000) {
  for (int i = 0; i < frames; ++i) {
    const auto& v = views[i % views.size()];
    h.inject("odom", odom_at(h.now(), v));
    h.inject("cloud/registered", cloud_at(h.now(), scene.scan(v, rays, rng)), Qos::sensor());
    h.run_for(0.1);
  }
}

}  // namespace

TEST(MappingComponent, BuildsMapScoresCompletenessPublishesAndSaves) {
  Tmp tmp;
  Scene s;
  s.room(6, 6, 2.5);
  std::mt19937 rng(1);
  // Reference: a dense scan from several stations (what the terrestrial scan is in the paper).
  std::vector<Eigen::Vector3f> ref;
  for (auto st :
       {Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(2, 2, 1.5), Eigen::Vector3d(-2, -2, 1.5)}) {
    auto p = s.scan(st, 150000, rng, -90, 90, 0.0);
    ref.insert(ref.end(), p.begin(), p.end());
  }
  ASSERT_TRUE(mapping::write_pcd(tmp("ref.pcd"), ref));

  peral::testing::Harness h;
  h.add("mapping", "map",
        "lidar_offset: [0, 0, 0]\nreference: " + tmp("ref.pcd") + "\noutput: " + tmp("out/map") +
            "\noctomap_period: 1.0\ncompleteness_csv: " + tmp("c.csv"));
  fs::create_directories(tmp("out"));
  auto& stats = h.record<msg::MapStats>("map/stats");
  auto& octo = h.record<msg::Octomap>("map/octomap", Qos::latched());
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  feed(h, s, {{0, 0, 0.3}, {1, 0, 0.3}, {0, 1, 0.3}}, 12, rng);
  // A cloud with NaN points (counted, rest inserted), one in the wrong frame, one without odom.
  auto pts = s.scan({0, 0, 0.3}, 1000, rng);
  pts.emplace_back(NAN, 0.f, 0.f);
  h.inject("odom", odom_at(h.now(), {0, 0, 0.3}));
  h.inject("cloud/registered", cloud_at(h.now(), pts), Qos::sensor());
  h.inject("cloud/registered", cloud_at(h.now(), pts, "lidar"), Qos::sensor());
  h.inject("cloud/registered", cloud_at(Time{h.now().ns + 5'000'000'000LL}, pts), Qos::sensor());
  h.run_for(1.2);
  ASSERT_FALSE(stats.empty());
  const auto& st = *stats.back().msg;
  EXPECT_EQ(st.frames_inserted(), 13u);
  EXPECT_GT(st.occupied_voxels(), 5000u);
  EXPECT_GT(st.free_voxels(), 1000u);
  EXPECT_GT(st.reference_voxels(), 10000u);
  EXPECT_GT(st.completeness(), 0.3);
  EXPECT_LE(st.completeness(), 1.0);
  EXPECT_GT(st.completeness_near_ground(), 0.3);
  EXPECT_GT(st.memory_bytes(), 0u);
  EXPECT_DOUBLE_EQ(st.resolution(), 0.05);
  // Completeness grows (or stays) over time.
  for (std::size_t i = 1; i < stats.size(); ++i)
    EXPECT_GE(stats[i].msg->completeness(), stats[i - 1].msg->completeness());

  ASSERT_FALSE(octo.empty());
  octomap::OcTree t(octo.back().msg->resolution());
  std::istringstream is(
      std::string(octo.back().msg->data().begin(), octo.back().msg->data().end()));
  t.readBinaryData(is);
  EXPECT_GT(t.getNumLeafNodes(), 1000u);

  ASSERT_FALSE(diag.empty());
  const auto& d = *diag.back().msg;
  EXPECT_EQ(counter(d, "non_finite_points"), 1);
  EXPECT_EQ(counter(d, "wrong_frame"), 1);
  EXPECT_EQ(counter(d, "no_origin"), 1);
  EXPECT_FALSE(h.failed("map"));

  h.stop();
  const auto saved = mapping::load_voxel_set(tmp("out/map.bt"), 0);
  ASSERT_TRUE(saved.ok) << saved.error;
  EXPECT_GT(saved.voxels.size(), 5000u);
  const auto pcd = mapping::load_voxel_set(tmp("out/map.pcd"), 0.05);
  ASSERT_TRUE(pcd.ok) << pcd.error;
  EXPECT_EQ(pcd.voxels.size(), saved.voxels.size());
  EXPECT_TRUE(fs::exists(tmp("c.csv")));
  for (auto& e : fs::directory_iterator(tmp("out")))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

TEST(MappingComponent, ConfirmsALyingDummyAndPublishesIt) {
  Scene s;
  s.room(10, 10, 2.5);
  const Eigen::Vector3d truth = s.dummy({1.0, 0.5, 0.0}, 0.4);
  std::mt19937 rng(2);
  peral::testing::Harness h;
  h.add("mapping", "map", "lidar_offset: [0, 0, 0]\ndetect_period: 0.5\noctomap_period: 10");
  auto& targets = h.record<msg::GroundTargets>("targets");
  h.start();
  std::vector<Eigen::Vector3d> views;
  for (int i = 0; i < 4; ++i)
    views.emplace_back(1.0 + 2.2 * std::cos(i * M_PI / 2 + 0.3),
                       0.5 + 2.2 * std::sin(i * M_PI / 2 + 0.3), 0.3);
  feed(h, s, views, 30, rng);
  ASSERT_FALSE(targets.empty());
  const auto& last = *targets.back().msg;
  ASSERT_EQ(last.targets().size(), 1u);
  const auto& t = last.targets()[0];
  EXPECT_TRUE(t.confirmed());
  EXPECT_GT(t.confidence(), 0.7);
  EXPECT_LT((Eigen::Vector3d(t.position().x(), t.position().y(), t.position().z()) - truth).norm(),
            0.2);
  EXPECT_NEAR(t.extent().x(), 1.71, 0.3);
  // The id stays the same across runs.
  for (const auto& r : targets)
    for (const auto& g : r.msg->targets()) EXPECT_EQ(g.id(), t.id());
}

TEST(MappingComponent, BadReferenceIsAClearConfigError) {
  Tmp tmp;
  std::ofstream(tmp("junk.pcd")) << "this is not a map\n";
  for (const auto& [file, needle] :
       {std::pair{tmp("missing.bt"), "does not exist"}, {tmp("junk.pcd"), "not a map"}}) {
    peral::testing::Harness h;
    try {
      h.add("mapping", "map", "reference: " + file);
      ADD_FAILURE() << "no error for " << file;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

// A person who walks away (the dummy disappears from the world): confirmed, then retracted,
// and the targets message says so. The mapper carves every ray as far as it reaches so the
// test measures the detector's side; how fast the default carving budget clears is issue 12's.
TEST(MappingComponent, PersonWalkingAwayIsRetracted) {
  Scene with, without;
  with.room(10, 10, 2.5);
  without.room(10, 10, 2.5);
  with.dummy({1.0, 0.5, 0.0}, 0.4);
  std::mt19937 rng(3);
  peral::testing::Harness h;
  h.add("mapping", "map",
        "lidar_offset: [0, 0, 0]\ndetect_period: 0.5\noctomap_period: 10\ncarve_rays: "
        "0\ncarve_range: 12");
  auto& targets = h.record<msg::GroundTargets>("targets");
  h.start();
  std::vector<Eigen::Vector3d> views;
  for (int i = 0; i < 4; ++i)
    views.emplace_back(1.0 + 2.2 * std::cos(i * M_PI / 2 + 0.3),
                       0.5 + 2.2 * std::sin(i * M_PI / 2 + 0.3), 0.3);
  feed(h, with, views, 30, rng);
  ASSERT_FALSE(targets.empty());
  ASSERT_EQ(targets.back().msg->targets().size(), 1u);
  const auto first = targets.back().msg->targets()[0];
  ASSERT_TRUE(first.confirmed());
  EXPECT_FALSE(first.retracted());
  EXPECT_GT(from_msg(first.confirmed_at()).ns, 0);
  // Gone: 5 s of the same views see the floor where it lay.
  const auto gone = h.now();
  feed(h, without, views, 50, rng, 8000);
  const msg::GroundTarget* retracted = nullptr;
  for (const auto& r : targets)
    for (const auto& g : r.msg->targets())
      if (g.retracted() && !retracted) retracted = &g;
  ASSERT_NE(retracted, nullptr) << "still confirmed 5 s after the person left";
  EXPECT_EQ(retracted->id(), first.id());
  EXPECT_FALSE(retracted->confirmed());
  EXPECT_LE(from_msg(retracted->retracted_at()).ns - gone.ns, 5'000'000'000LL);
  // Retracted targets stay listed in later messages.
  ASSERT_EQ(targets.back().msg->targets().size(), 1u);
  EXPECT_TRUE(targets.back().msg->targets()[0].retracted());
}

// Dirty regions: a pass whose box holds no changed voxel reuses the last detections; the
// targets it publishes are the same as full passes would give.
TEST(MappingComponent, DirtyRegionPassesEqualFullPasses) {
  Scene s;
  s.room(10, 10, 2.5);
  s.dummy({1.0, 0.5, 0.0}, 0.4);
  std::vector<Eigen::Vector3d> views;
  for (int i = 0; i < 4; ++i)
    views.emplace_back(1.0 + 2.2 * std::cos(i * M_PI / 2 + 0.3),
                       0.5 + 2.2 * std::sin(i * M_PI / 2 + 0.3), 0.3);
  std::vector<std::vector<std::tuple<std::uint32_t, double, double, bool>>> runs[2];
  double clean[2] = {0, 0};
  for (int mode = 0; mode < 2; ++mode) {
    std::mt19937 rng(5);
    peral::testing::Harness h;
    h.add("mapping", "map",
          std::string("lidar_offset: [0, 0, 0]\ndetect_period: 0.5\noctomap_period: "
                      "10\ndetect_dirty_only: ") +
              (mode ? "true" : "false"));
    auto& targets = h.record<msg::GroundTargets>("targets");
    auto& diag = h.record<msg::Diagnostics>("diagnostics");
    h.start();
    feed(h, s, views, 24, rng);
    h.run_for(3.0);  // nothing new: every pass is clean
    for (const auto& r : targets) {
      runs[mode].emplace_back();
      for (const auto& g : r.msg->targets())
        runs[mode].back().emplace_back(g.id(), g.position().x(), g.position().y(), g.confirmed());
    }
    ASSERT_FALSE(diag.empty());
    clean[mode] = counter(*diag.back().msg, "detector_clean_passes");
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_EQ(clean[0], 0.0);
  EXPECT_GE(clean[1], 4.0);
  ASSERT_FALSE(runs[1].empty());
  ASSERT_EQ(runs[1].back().size(), 1u);
  EXPECT_TRUE(std::get<3>(runs[1].back()[0]));
}
