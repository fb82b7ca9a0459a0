// Same seed = identical output; different seed = different noise.
#include <gtest/gtest.h>

#include <cstring>

#include "peral/sim/simulator.hpp"

using namespace peral::sim;

namespace {
SimOutput run(std::uint64_t seed) {
  static const World w = World::load(World::resolve("lab"));
  Simulator sim(w, SimConfig{}, seed);
  SimOutput out;
  for (int i = 1; i <= 5; ++i) {
    sim.set_wheels(8.0 + i, 10.0 - i);
    sim.advance_to(0.1 * i, out);
  }
  return out;
}
bool same(const SimOutput& a, const SimOutput& b) {
  if (a.frames.size() != b.frames.size() || a.imu.size() != b.imu.size()) return false;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const auto& pa = a.frames[i].points;
    const auto& pb = b.frames[i].points;
    if (pa.size() != pb.size() ||
        std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(LidarPoint)) != 0)
      return false;
  }
  for (std::size_t i = 0; i < a.imu.size(); ++i)
    if (a.imu[i].gyro != b.imu[i].gyro || a.imu[i].accel != b.imu[i].accel) return false;
  return true;
}
}  // namespace

TEST(Determinism, SameSeedSameOutputDifferentSeedDiffers) {
  const SimOutput a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.frames.size(), 5u);
  EXPECT_TRUE(same(a, b));
  EXPECT_FALSE(same(a, c));
  // The trajectory itself is noise-free physics: identical for any seed.
  EXPECT_EQ(a.truth.back().state.robot.translation(), c.truth.back().state.robot.translation());
}
