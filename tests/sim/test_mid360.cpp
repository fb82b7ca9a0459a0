// MID360 model: frame size, FOV limits, non-repetitive coverage growth, analytic ranges,
// noise level, max range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "peral/sim/simulator.hpp"

using namespace peral::sim;

namespace {

std::vector<LidarFrame> run_static(const World& w, double seconds, SimConfig cfg = {}) {
  Simulator sim(w, cfg, 11);
  SimOutput out;
  sim.advance_to(seconds, out);
  return out.frames;
}

double coverage(const Mid360Model& m, std::uint64_t n) {
  std::set<int> cells;
  for (std::uint64_t k = 0; k < n; ++k) {
    const Eigen::Vector3f d = m.direction(k);
    const double az = std::atan2(d.y(), d.x()) * 180 / M_PI + 180,
                 el = std::asin(d.z()) * 180 / M_PI + 7;
    cells.insert(int(std::floor(az)) * 100 + int(std::floor(el)));
  }
  return double(cells.size()) / (360.0 * 59.0);
}

}  // namespace

TEST(Mid360, PointsPerFrameWithin5PercentOf20k) {
  const World w = World::load(World::resolve("lab"));
  const auto frames = run_static(w, 0.5);
  ASSERT_EQ(frames.size(), 5u);
  for (const auto& f : frames) {
    EXPECT_EQ(f.emitted, 20000u);
    EXPECT_NEAR(double(f.points.size()), 20000.0, 1000.0);
  }
}

TEST(Mid360, ElevationLimitsAndTimesInTheLidarFrame) {
  const World w = World::load(World::resolve("lab"));
  const auto frames = run_static(w, 0.3);
  ASSERT_FALSE(frames.empty());
  double el_min = 90, el_max = -90;
  for (const auto& f : frames) {
    float tprev = -1;
    for (const auto& p : f.points) {
      const double el = std::atan2(p.z, std::hypot(p.x, p.y)) * 180 / M_PI;
      el_min = std::min(el_min, el);
      el_max = std::max(el_max, el);
      EXPECT_GE(p.t, 0.f);
      EXPECT_LT(p.t, 0.1f);
      EXPECT_GE(p.t, tprev);
      tprev = p.t;
    }
  }
  EXPECT_GE(el_min, -7.0 - 1e-3);
  EXPECT_LE(el_max, 52.0 + 1e-3);
  EXPECT_LT(el_min, -6.5);  // the whole band is used
  EXPECT_GT(el_max, 51.5);
}

TEST(Mid360, CoverageGrowsWithIntegrationTime) {
  Mid360Model m;
  const double c01 = coverage(m, 20000), c1 = coverage(m, 200000);
  EXPECT_LT(c01, 0.6) << "0.1 s already covers " << c01;
  EXPECT_GT(c1, 0.9);
  EXPECT_GT(c1, 1.6 * c01) << "0.1 s: " << c01 << ", 1 s: " << c1;
  // Non-repetitive: frame 2 does not retrace frame 1.
  EXPECT_GT(coverage(m, 40000), c01 * 1.3);
}

TEST(Mid360, RayToPlaneAndBoxReturnsAnalyticDistance) {
  const World w = World::parse(
      "name: t\nfloor: {x: [-50, 50], y: [-50, 50]}\nobjects:\n  - box: {center: [6, 0, 1], size: "
      "[2, 4, 2]}\n",
      "analytic", ".");
  RayCaster rc(w.mesh);
  const Eigen::Vector3f o(0, 0, 1.0);
  for (double el_deg : {-5.0, -10.0, -30.0, -60.0}) {  // floor plane: range = h / sin(-el)
    const double el = el_deg * M_PI / 180;
    const Ray r{
        o, Eigen::Vector3f(-float(std::cos(el)), 0.3f * float(std::cos(el)), float(std::sin(el)))
               .normalized()};  // away from the box
    const RayHit h = rc.cast_one(r);
    ASSERT_TRUE(h.hit());
    EXPECT_NEAR(h.range, 1.0 / -r.dir.z(), 1e-4) << el_deg;
  }
  for (double az_deg : {0.0, 10.0, -20.0}) {  // box face at x = 5
    const double az = az_deg * M_PI / 180;
    const Ray r{o, Eigen::Vector3f(float(std::cos(az)), float(std::sin(az)), 0.f)};
    const RayHit h = rc.cast_one(r);
    ASSERT_TRUE(h.hit());
    EXPECT_NEAR(h.range, 5.0 / std::cos(az), 1e-4) << az_deg;
    EXPECT_NEAR(h.cos_incidence, std::cos(az), 1e-4);
  }
  // The measurement adds the configured Gaussian noise: mean and sigma check.
  Mid360Model m;
  Rng rng(5);
  const RayHit h = rc.cast_one({o, Eigen::Vector3f(1, 0, 0)});
  double s = 0, s2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = m.measure(h, rng) - 5.0;
    s += e;
    s2 += e * e;
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(double(n)));
  EXPECT_NEAR(sd, 0.02, 0.001);
}

TEST(Mid360, NoPointsBeyondMaxRange) {
  // White walls (0.85): one at 30 m must be seen, one at 80 m never (range ceiling 70 m).
  const World w = World::parse(
      "name: far\nfloor: {x: [-100, 100], y: [-100, 100]}\nstart: [0, 0, 0]\nobjects:\n"
      "  - wall: {from: [30, -40], to: [30, 40], height: 20}\n"
      "  - wall: {from: [-80, -90], to: [-80, 90], height: 70}\n",
      "far", ".");
  const auto frames = run_static(w, 0.3);
  std::size_t near_wall = 0, far_wall = 0;
  double max_r = 0;
  for (const auto& f : frames)
    for (const auto& p : f.points) {
      const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      max_r = std::max(max_r, r);
      if (p.x > 29.0) ++near_wall;
      if (p.x < -75.0) ++far_wall;
    }
  EXPECT_LE(max_r, 70.0);
  EXPECT_GT(near_wall, 100u);
  EXPECT_EQ(far_wall, 0u);
}

TEST(Mid360, BatchDirectionsMatchSingle) {
  Mid360Model m;
  std::vector<Eigen::Vector3f> batch(5000);
  const std::uint64_t k0 = 123456789;
  m.directions(k0, batch.size(), batch.data());
  for (std::size_t i = 0; i < batch.size(); i += 7)
    EXPECT_LT((batch[i] - m.direction(k0 + i)).norm(), 1e-5f) << i;
}

// Embree selects AVX2/AVX-512 kernels at run time; their hit distances differ from SSE's in the
// last bits, which the closed loop amplifies into different experiment numbers on different CPUs.
// The default device is pinned so that every x86-64 CPU with AVX2 computes the same bits.
TEST(RayCaster, DefaultDeviceGivesTheSameBitsAsTheBaselineIsa) {
#if !(defined(__x86_64__) && defined(__GNUC__))
  GTEST_SKIP() << "ISA pinning applies to x86-64 only";
#else
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))
    GTEST_SKIP() << "CPU without AVX2/FMA";
  const World w = World::load(World::resolve("lab"));
  RayCaster pinned(w.mesh);
  RayCaster baseline(w.mesh, {}, "threads=1,set_affinity=0,isa=avx2");
  std::vector<Ray> rays;
  std::uint64_t s = 12345;
  auto u = [&] {  // LCG in [-1, 1): no library RNG, so the rays themselves are portable
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return float(static_cast<double>(s >> 11) * 0x1.0p-53) * 2.f - 1.f;
  };
  for (int i = 0; i < 50000; ++i) {
    const Eigen::Vector3f o(2.f * u(), 2.f * u(), 0.17f + 0.05f * u());
    rays.push_back({o, Eigen::Vector3f(u(), u(), 0.4f * u()).normalized()});
  }
  std::vector<RayHit> a(rays.size()), b(rays.size());
  pinned.cast(rays, 0.1f, 70.f, a);
  baseline.cast(rays, 0.1f, 70.f, b);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (std::memcmp(&a[i].range, &b[i].range, sizeof(float)) != 0 ||
        a[i].primitive != b[i].primitive)
      ++differ;
  EXPECT_EQ(differ, 0u) << "of " << rays.size() << " rays";
#endif
}
