// What the real scan pair's registration error is made of: registers ../shared/data/real_scan_pair
// with several front-end settings and scores every solution, and relative.txt itself, by the
// point-to-point and point-to-plane residuals of the full-resolution source against the
// full-resolution target (a reference that is not better than our solution by these residuals
// cannot tell which of the two is right).   Usage: scan_pair_analysis [DIR]
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "peral/odometry/scan_registration.hpp"
#include "peral/odometry/so3.hpp"
#include "peral/odometry/voxel_downsample.hpp"
#include "peral/util/pcd.hpp"

using namespace peral::odometry;

namespace {
std::vector<Eigen::Vector3f> downsample(const std::vector<Eigen::Vector3f>& in, double res) {
  if (res <= 0) return in;
  VoxelDownsample ds(res);
  std::vector<std::uint32_t> keep;
  ds.apply(in, keep);
  std::vector<Eigen::Vector3f> out;
  for (auto i : keep) out.push_back(in[i]);
  return out;
}

struct Residuals {
  double p2p{0}, p2l{0}, p2l_near{0};  ///< [m] medians
  int n{0};
};

double median(std::vector<double>& v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Every 3rd source point: distance to the nearest full-resolution target point (point-to-point)
// and to the plane of its 8 nearest neighbours in the 0.1 m target (0.2-0.4 m patches, so real
// range noise does not decide the normal); planar patches only; medians (robust to the parts
// the two scans do not share). p2l_near: source points closer than 10 m.
Residuals score(const VoxelMap& full, const VoxelMap& coarse,
                const std::vector<Eigen::Vector3f>& src, const Eigen::Isometry3d& T) {
  Residuals r;
  VoxelMap::Knn nn;
  std::vector<double> p2p, p2l, near;
  for (std::size_t i = 0; i < src.size(); i += 3) {
    const Eigen::Vector3f q = (T * src[i].cast<double>()).cast<float>();
    full.knn(q, 1, 0.25f, nn);
    if (nn.n < 1) continue;
    const double d_pt = std::sqrt(nn.d2[0]);
    coarse.knn(q, 8, 1.0f, nn);
    if (nn.n < 8) continue;
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (int k = 0; k < nn.n; ++k) c += nn.pts[k];
    c /= float(nn.n);
    Eigen::Matrix3f C = Eigen::Matrix3f::Zero();
    for (int k = 0; k < nn.n; ++k) C += (nn.pts[k] - c) * (nn.pts[k] - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es;
    es.computeDirect(C);
    if (es.eigenvalues()(0) > 0.05f * es.eigenvalues()(1)) continue;  // planar patches only
    const double d = std::abs(es.eigenvectors().col(0).dot(q - c));
    p2p.push_back(d_pt);
    p2l.push_back(d);
    if (src[i].norm() < 10.f) near.push_back(d);
    ++r.n;
  }
  r.p2p = median(p2p);
  r.p2l = median(p2l);
  r.p2l_near = median(near);
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1]
                                             : std::filesystem::path(PERAL_SOURCE_DIR) / ".." /
                                                   "shared" / "data" / "real_scan_pair";
  if (!std::filesystem::exists(dir / "relative.txt")) {
    std::printf("real scan pair not found at %s: nothing to analyse\n", dir.c_str());
    return 0;
  }
  const auto target_file = peral::util::read_pcd((dir / "251370668.pcd").string());
  const auto source_file = peral::util::read_pcd((dir / "251371071.pcd").string());
  for (const auto* f : {&target_file, &source_file})
    if (!f->ok) {
      std::fprintf(stderr, "%s\n", f->error.c_str());
      return 2;
    }
  const auto& target = target_file.points;
  const auto& source = source_file.points;
  Eigen::Matrix4d M;
  std::ifstream rel(dir / "relative.txt");
  for (int i = 0; i < 16; ++i) rel >> M(i / 4, i % 4);
  const Eigen::Isometry3d T_ref(M);
  VoxelMap full({0.5, 1000, 0.0, 1e4, 27});
  full.insert(target);
  VoxelMap coarse({0.5, 1000, 0.0, 1e4, 27});
  coarse.insert(downsample(target, 0.1));

  std::printf(
      "| solution | t err vs relative.txt [cm] | r err [deg] | p2p median [mm] | p2plane median "
      "[mm] | p2plane < 10 m [mm] | matched |\n|---|---|---|---|---|---|---|\n");
  auto row = [&](const char* name, const Eigen::Isometry3d& T) {
    const Eigen::Isometry3d d = T_ref.inverse() * T;
    const Residuals r = score(full, coarse, source, T);
    std::printf("| %s | %.2f | %.3f | %.1f | %.1f | %.1f | %d |\n", name,
                100 * d.translation().norm(), Eigen::AngleAxisd(d.rotation()).angle() * 180 / M_PI,
                1000 * r.p2p, 1000 * r.p2l, 1000 * r.p2l_near, r.n);
  };
  row("relative.txt", T_ref);
  row("identity", Eigen::Isometry3d::Identity());
  struct Variant {
    const char* name;
    double target_ds, source_ds;
    int knn;
    double gate, plane_dev;
  };
  const Variant variants[] = {
      {"test setup: map 0.1, src 0.2, k5, gate 0.1", 0.1, 0.2, 5, 0.1, 0.1},
      {"src 0.1", 0.1, 0.1, 5, 0.1, 0.1},
      {"src 0.4", 0.1, 0.4, 5, 0.1, 0.1},
      {"map full res, src 0.2", 0.0, 0.2, 5, 0.1, 0.1},
      {"k8", 0.1, 0.2, 8, 0.1, 0.1},
      {"gate 0.05", 0.1, 0.2, 5, 0.05, 0.1},
      {"plane dev 0.05", 0.1, 0.2, 5, 0.1, 0.05},
      {"k8, map full res, src 0.1", 0.0, 0.1, 8, 0.1, 0.1},
  };
  for (const auto& v : variants) {
    VoxelMap map({0.5, v.target_ds > 0 ? 20 : 200, v.target_ds > 0 ? 0.1 : 0.0, 1000, 7});
    map.insert(downsample(target, v.target_ds));
    const auto src = downsample(source, v.source_ds);
    ScanRegistrationConfig cfg;
    cfg.plane.knn = v.knn;
    cfg.plane.max_plane_dev = v.plane_dev;
    cfg.plane.gate = 0.5;
    cfg.plane.max_residual = 1.0;
    cfg.max_iterations = 50;
    RegistrationResult r = ScanRegistration(cfg).align(map, src, Eigen::Isometry3d::Identity());
    cfg.plane.gate = v.gate;
    cfg.plane.max_residual = 0.3;
    r = ScanRegistration(cfg).align(map, src, r.pose);
    row(v.name, r.pose);
    // Converged? One more pass from the result must not move it.
    const RegistrationResult again = ScanRegistration(cfg).align(map, src, r.pose);
    const Eigen::Isometry3d d = r.pose.inverse() * again.pose;
    std::printf(
        "|   (re-run from result moves %.2f mm, %.4f deg; %d iterations, converged %d) | | | | | | "
        "|\n",
        1000 * d.translation().norm(), Eigen::AngleAxisd(d.rotation()).angle() * 180 / M_PI,
        r.iterations, int(r.converged));
  }
  return 0;
}
