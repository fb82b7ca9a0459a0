// Registration on real data: the real scan pair (../shared/data/real_scan_pair) aligns to its
// ground-truth relative pose within 5 cm and 0.5 degrees.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "peral/odometry/scan_registration.hpp"
#include "peral/odometry/voxel_downsample.hpp"
#include "peral/util/pcd.hpp"

using namespace peral::odometry;

namespace {
std::vector<Eigen::Vector3f> downsample(const std::vector<Eigen::Vector3f>& in, double res) {
  VoxelDownsample ds(res);
  std::vector<std::uint32_t> keep;
  ds.apply(in, keep);
  std::vector<Eigen::Vector3f> out;
  for (auto i : keep) out.push_back(in[i]);
  return out;
}
}  // namespace

TEST(ScanRegistration, RealScanPairMatchesGroundTruth) {
  const std::filesystem::path dir =
      std::filesystem::path(PERAL_SOURCE_DIR) / ".." / "shared" / "data" / "real_scan_pair";
  if (!std::filesystem::exists(dir / "relative.txt"))
    GTEST_SKIP() << "real scan pair not found at " << dir << " (needs ../shared next to the repo)";
  const auto target_file = peral::util::read_pcd((dir / "251370668.pcd").string());
  const auto source_file = peral::util::read_pcd((dir / "251371071.pcd").string());
  ASSERT_TRUE(target_file.ok) << target_file.error;
  ASSERT_TRUE(source_file.ok) << source_file.error;
  const auto& target = target_file.points;
  const auto& source = source_file.points;
  ASSERT_GT(target.size(), 10000u);
  Eigen::Matrix4d T_true;
  std::ifstream rel(dir / "relative.txt");
  for (int i = 0; i < 16; ++i) rel >> T_true(i / 4, i % 4);
  ASSERT_TRUE(rel) << "relative.txt: expected 16 numbers";

  VoxelMap map({0.5, 20, 0.1, 1000, 7});
  map.insert(downsample(target, 0.1));
  const auto src = downsample(source, 0.2);
  ScanRegistrationConfig cfg;
  cfg.plane.max_nn_dist = 1.0;
  cfg.plane.gate = 0.5;
  cfg.plane.max_residual = 1.0;
  cfg.max_iterations = 50;
  // Coarse pass with a generous gate, then a tight pass.
  RegistrationResult r = ScanRegistration(cfg).align(map, src, Eigen::Isometry3d::Identity());
  cfg.plane.gate = 0.1;
  cfg.plane.max_residual = 0.3;
  r = ScanRegistration(cfg).align(map, src, r.pose);

  const Eigen::Matrix4d delta = T_true.inverse() * r.pose.matrix();
  const double t_err = delta.block<3, 1>(0, 3).norm();
  const double r_err =
      Eigen::AngleAxisd(Eigen::Matrix3d(delta.block<3, 3>(0, 0))).angle() * 180 / M_PI;
  RecordProperty("translation_error_m", std::to_string(t_err));
  RecordProperty("rotation_error_deg", std::to_string(r_err));
  std::printf("scan pair: %zu/%zu pts, inliers %d, iters %d, t_err %.4f m, r_err %.4f deg\n",
              src.size(), target.size(), r.inliers, r.iterations, t_err, r_err);
  EXPECT_LT(t_err, 0.05);
  EXPECT_LT(r_err, 0.5);
}
