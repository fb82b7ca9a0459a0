// MID360 return model (return_model.hpp): grazing floors lose returns as P ∝ ρ cos θ / r² says,
// the datasheet ranges (40 m @ 10 %, 70 m @ 80 %) come out, a horizontal MID360 at 0.19 m gets
// the floor-return density the model predicts at 2, 4 and 8 m, and the elevation density is
// uniform over −7°..52°.
#include <gtest/gtest.h>

#include <cmath>

#include "peral/sim/mid360_model.hpp"
#include "peral/sim/world.hpp"

using namespace peral::sim;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// q = (ρ/ρ_ref) cos θ (r_ref/r)², p = q⁴/(1+q⁴), written out here independently of the model.
double expected_p(double rho, double cos_inc, double r) {
  const double q = rho / 0.10 * cos_inc * (40.0 / r) * (40.0 / r);
  return std::pow(q, 4) / (1 + std::pow(q, 4));
}

/// Share of `n` draws of `hit` that return, by the model's own sampling.
double returned_share(const ReturnModel& m, const RayHit& hit, int n, std::uint64_t seed) {
  Rng rng(seed);
  int k = 0;
  for (int i = 0; i < n; ++i) k += m.measure(hit, rng) >= 0.f;
  return double(k) / n;
}

World flat_floor(double half, double reflectivity) {
  return World::parse("name: f\nfloor: {x: [" + std::to_string(-half) + ", " +
                          std::to_string(half) + "], y: [" + std::to_string(-half) + ", " +
                          std::to_string(half) +
                          "], reflectivity: " + std::to_string(reflectivity) + "}\n",
                      "floor", ".");
}

}  // namespace

TEST(ReturnModel, FloorLosesReturnsWithIncidenceAsTheModelSays) {
  // Same 20 m range to a concrete floor (ρ 0.24), incidence from 0° to 88°: the sensor height is
  // r cos θ. Ray cast for real so cos θ and ρ come from the hit.
  const World w = flat_floor(50, 0.24);
  RayCaster rc(w.mesh);
  const ReturnModel model;
  const double r = 20.0;
  double prev = 1.1;
  for (double inc_deg : {0.0, 60.0, 80.0, 84.0, 86.0, 88.0}) {
    const double inc = inc_deg * kDeg, h = r * std::cos(inc);
    const Ray ray{Eigen::Vector3f(0, 0, float(h)),
                  Eigen::Vector3f(float(std::sin(inc)), 0, -float(std::cos(inc)))};
    const RayHit hit = rc.cast_one(ray);
    ASSERT_TRUE(hit.hit());
    ASSERT_NEAR(hit.range, r, 1e-3);
    ASSERT_NEAR(hit.cos_incidence, std::cos(inc), 1e-4);
    ASSERT_FLOAT_EQ(hit.reflectivity, 0.24f);
    const double p = expected_p(0.24, std::cos(inc), r);
    EXPECT_NEAR(model.probability(hit.reflectivity, hit.cos_incidence, hit.range), p, 1e-4)
        << inc_deg;
    const int n = 20000;
    const double share = returned_share(model, hit, n, 7 + std::uint64_t(inc_deg));
    EXPECT_NEAR(share, p, 4 * std::sqrt(p * (1 - p) / n) + 2e-3)
        << "incidence " << inc_deg << " deg";
    EXPECT_LT(share, prev) << "returns must thin out as incidence grows (" << inc_deg << " deg)";
    prev = share;
  }
  EXPECT_LT(prev, 0.05);  // 88 deg at 20 m: almost nothing
}

TEST(ReturnModel, WallAtTenAndEightyPercentGivesTheDatasheetRanges) {
  const ReturnModel model;
  EXPECT_NEAR(model.range_at(0.10), 40.0, 1e-9);
  EXPECT_NEAR(model.range_at(0.80), 70.0, 1e-9);  // the ceiling, below the r^2 law's 113 m
  for (double rho : {0.10, 0.80}) {
    const World w = World::parse(
        "name: wall\nfloor: {x: [-1, 1], y: [-1, 1]}\nobjects:\n"
        "  - box: {center: [100, 0, 0], size: [1, 100, 100], reflectivity: " +
            std::to_string(rho) + "}\n",
        "wall", ".");
    RayCaster rc(w.mesh);
    auto share_at = [&](double d) {  // sensor d metres in front of the wall face (x = 99.5)
      const RayHit hit =
          rc.cast_one({Eigen::Vector3f(float(99.5 - d), 0, 0), Eigen::Vector3f(1, 0, 0)});
      EXPECT_TRUE(hit.hit());
      EXPECT_NEAR(hit.range, d, 1e-3);
      return returned_share(model, hit, 10000, 3);
    };
    if (rho < 0.5) {
      EXPECT_GT(share_at(30.0), 0.9);
      EXPECT_NEAR(share_at(40.0), 0.5, 0.03);
      EXPECT_NEAR(share_at(50.0), expected_p(rho, 1.0, 50.0), 0.02);  // 0.14: the soft threshold
      EXPECT_LT(share_at(56.0), 0.1);
    } else {
      EXPECT_GT(share_at(60.0), 0.97);
      EXPECT_GT(share_at(69.5), 0.95);
      EXPECT_EQ(share_at(70.5), 0.0);
    }
  }
}

TEST(ReturnModel, RangeNoiseGrowsWithTheFootprintOnInclinedSurfaces) {
  const ReturnModel model;
  EXPECT_NEAR(model.range_sigma(0.10, 1.0, 10.0), 0.02,
              1e-9);  // datasheet 2 cm at normal incidence
  EXPECT_NEAR(model.range_sigma(0.10, 1.0, 40.0), 0.02 * 4.0, 1e-9);  // q = 1: sigma0 sqrt(16/1)
  // Floor at 4 m from 0.19 m: tan θ = sqrt(4² − 0.19²)/0.19, σ_fp = r δ tan θ / √12.
  const double c = 0.19 / 4.0, tn = std::sqrt(1 - c * c) / c,
               fp = 4.0 * 0.0049 * tn / std::sqrt(12.0);
  EXPECT_NEAR(model.range_sigma(1.0, c, 4.0), std::hypot(0.02, fp), 1e-9);  // bright: q > 16
  // Sampled: mean unbiased, σ as stated (a bright floor so almost all draws return).
  RayHit hit;
  hit.range = 4.0f;
  hit.cos_incidence = float(c);
  hit.reflectivity = 1.0f;
  Rng rng(9);
  double s = 0, s2 = 0;
  int n = 0;
  for (int i = 0; i < 40000; ++i) {
    const float m = model.measure(hit, rng);
    if (m < 0) continue;
    s += m - 4.0;
    s2 += (m - 4.0) * (m - 4.0);
    ++n;
  }
  ASSERT_GT(n, 30000);
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(sd, std::hypot(0.02, fp), 0.05 * std::hypot(0.02, fp));
}

TEST(Mid360Pattern, ElevationDensityIsUniformOverTheBand) {
  const Mid360Model m;
  const std::uint64_t n = 400000;  // 2 s
  std::vector<Eigen::Vector3f> d(n);
  m.directions(0, n, d.data());
  int low5 = 0, bins[59] = {};
  for (const auto& v : d) {
    const double el = std::asin(std::clamp(double(v.z()), -1.0, 1.0)) / kDeg;
    low5 += el < -2.0;
    ++bins[std::clamp(int(std::floor(el + 7.0)), 0, 58)];
  }
  EXPECT_NEAR(double(low5) / n, 5.0 / 59.0, 0.005);  // was 19 % with the sinusoidal sweep
  for (int b = 0; b < 59; ++b)
    EXPECT_NEAR(double(bins[b]) / n, 1.0 / 59.0, 0.25 / 59.0) << "bin " << b - 7 << " deg";
}

TEST(Mid360Pattern, HorizontalSensorAt019mGetsThePredictedFloorDensity) {
  // Fixed horizontal MID360 at 0.19 m (the mecanum baseline's optical centre) over a concrete
  // floor.
  const double h = 0.19, rho = 0.24;
  const World w = flat_floor(30, rho);
  RayCaster rc(w.mesh);
  const Mid360Model m;
  const std::uint64_t n = 2000000;  // 10 s of emissions
  std::vector<Eigen::Vector3f> dirs(n);
  m.directions(0, n, dirs.data());
  std::vector<Ray> rays(n);
  for (std::uint64_t k = 0; k < n; ++k) rays[k] = {Eigen::Vector3f(0, 0, float(h)), dirs[k]};
  std::vector<RayHit> hits(n);
  rc.cast(rays, 0.f, 70.f, hits);
  Rng rng(21);
  const double band = 59.0 * kDeg;
  for (double rc_m : {2.0, 4.0, 8.0}) {
    const double r0 = rc_m - 0.25, r1 = rc_m + 0.25;
    std::size_t returned = 0;
    for (std::uint64_t k = 0; k < n; ++k) {
      const float r = m.measure(hits[k], rng);
      if (r < 0) continue;
      const Eigen::Vector3f p = dirs[k] * r;
      const double ground = std::hypot(p.x(), p.y());
      if (std::abs(p.z() + h) < 0.5 && ground >= r0 && ground < r1) ++returned;
    }
    // Prediction: rays per unit elevation are uniform (n / band); a floor ring at ground distance g
    // subtends d(el) = h / (g² + h²) dg; each returns with p(ρ, h/R, R), R = sqrt(g² + h²).
    double predicted = 0;
    const int steps = 200;
    for (int i = 0; i < steps; ++i) {
      const double g = r0 + (r1 - r0) * (i + 0.5) / steps, R = std::hypot(g, h);
      predicted += double(n) / band * h / (R * R) * (r1 - r0) / steps * expected_p(rho, h / R, R);
    }
    EXPECT_GT(predicted, 100.0) << rc_m;
    // Range noise moves a few points across the ring edges (symmetric), hence 8 % + 4 sigma.
    EXPECT_NEAR(double(returned), predicted, 0.08 * predicted + 4 * std::sqrt(predicted))
        << "floor ring at " << rc_m << " m: " << returned << " returns, model predicts "
        << predicted;
  }
}
