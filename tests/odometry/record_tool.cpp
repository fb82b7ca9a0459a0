// odometry_record: record a simulator scenario to an MCAP file (imu, lidar/raw,
// sim/ground_truth), which `peral play` can feed to a host:
//   odometry_record lab_fig8_exc_on out.mcap
#include <cstdio>
#include <exception>

#include "sim_recordings.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENARIO FILE.mcap\n", argv[0]);
    return 2;
  }
  try {
    peral::odometry::test::record(peral::odometry::test::scenario(argv[1]), 1, argv[2]);
    const auto rec = peral::odometry::test::load_recording(argv[2]);
    std::printf("%s: %zu IMU samples, %zu frames, %zu truth samples\n", argv[2], rec.imu.size(),
                rec.frames.size(), rec.truth.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odometry_record: %s\n", e.what());
    return 1;
  }
  return 0;
}
