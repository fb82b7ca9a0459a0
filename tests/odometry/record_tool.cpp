// odometry_record: write a simulator scenario to a recording file.
//   odometry_record lab_fig8_exc_on out.rec
#include <cstdio>
#include <exception>

#include "sim_recordings.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENARIO FILE.rec\n", argv[0]);
    return 2;
  }
  try {
    const auto rec = peral::odometry::test::simulate(peral::odometry::test::scenario(argv[1]), 1);
    rec.save(argv[2]);
    std::printf("%s: %zu IMU samples, %zu frames, %zu truth samples\n", argv[2], rec.imu.size(),
                rec.frames.size(), rec.truth.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odometry_record: %s\n", e.what());
    return 1;
  }
  return 0;
}
