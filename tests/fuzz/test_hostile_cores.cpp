// Issue 13, session 6: hostile input found in algorithm cores (world meshes, odometry deskew), each
// case a regression test. Built when the areas that own the cores are (PERAL_AREAS).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#ifdef PERAL_HAVE_SIM
#include "peral/sim/triangle_mesh.hpp"
#include "peral/sim/world.hpp"
#endif
#ifdef PERAL_HAVE_ODOMETRY
#include "peral/odometry/deskew.hpp"
#include "peral/odometry/voxel_downsample.hpp"
#endif

namespace {

[[maybe_unused]] std::string write_tmp(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("peral_hostile_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

#ifdef PERAL_HAVE_SIM
using peral::sim::load_mesh_file;
using peral::sim::TriangleMesh;

namespace {
std::string mesh_error(const std::string& name, const std::string& text) {
  TriangleMesh m;
  std::string why;
  if (load_mesh_file(write_tmp(name, text), m, &why)) return "";
  EXPECT_FALSE(why.empty());
  return why;
}
}  // namespace

// A face count of 2e9 in a PLY allocated 8 GB (bad_alloc, or the OOM killer); "element vertex -1"
// was read into a size_t as 2^64-1.
TEST(HostileMesh, PlyCountsBeyondTheFileAreRefused) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
      "0\n";
  EXPECT_EQ(mesh_error("ok.ply", head + "3 0 1 2\n"), "");
  EXPECT_NE(mesh_error("f.ply", head + "2000000000 0 1 2\n").find("bad face line 0"),
            std::string::npos);
  EXPECT_NE(mesh_error("v.ply", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n")
                .find("bad element line"),
            std::string::npos);
}

// OBJ face indices went through atoi: "abc" became 0 (then -1, caught late), 99999999999
// overflowed int, and a negative index near INT_MIN overflowed the relative-index arithmetic.
TEST(HostileMesh, ObjIndicesAreParsedNotGuessed) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(mesh_error("ok.obj", v + "f 1/1/1 2//1 -1\n"), "");
  EXPECT_NE(mesh_error("a.obj", v + "f 1 abc 3\n").find(":4: bad face index 'abc'"),
            std::string::npos);
  EXPECT_NE(mesh_error("b.obj", v + "f 1 2 99999999999\n").find("bad face index"),
            std::string::npos);
  EXPECT_NE(mesh_error("c.obj", v + "f 1 2 -2147483648\n").find("bad face index"),
            std::string::npos);
  EXPECT_NE(mesh_error("d.obj", v + "f 1 2 4\n").find("face index out of range"),
            std::string::npos);
}

// A vertex at 3e38 m (a finite float) made the world transform overflow to inf.
TEST(HostileMesh, HugeVerticesAreRefused) {
  EXPECT_NE(mesh_error("h.obj", "v 3e38 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").find(":1: bad vertex"),
            std::string::npos);
  EXPECT_NE(mesh_error("h.ply",
                       "ply\nformat ascii 1.0\nelement vertex 3\nelement face 1\nend_header\n"
                       "0 0 0\n1 -3e38 0\n0 1 0\n3 0 1 2\n")
                .find("bad vertex line 1"),
            std::string::npos);
}

namespace {
std::string world_error(const std::string& objects) {
  try {
    peral::sim::World::parse(
        "name: x\nfloor: {x: [-4.0, 4.0], y: [-3.0, 3.0]}\nobjects:\n" + objects, "w.yaml", ".");
  } catch (const peral::sim::WorldError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// fuzz_world: 1e300 passed the world loader's finiteness check and became an inf vertex, a NaN in
// a list was not checked at all, segments 1e12 overflowed int (UB) and 5e7 allocated gigabytes.
TEST(HostileWorld, NumbersAreFiniteAndBounded) {
  EXPECT_EQ(world_error("  - box: {center: [1, 0, 0.5], size: [1, 1, 1]}\n"), "");
  EXPECT_NE(world_error("  - box: {center: [1e300, 0, 0], size: [1, 1, 1]}\n")
                .find("w.yaml:4: key 'center': expected a finite number within ±1e5"),
            std::string::npos);
  EXPECT_NE(world_error("  - box: {center: [.nan, 0, 0], size: [1, 1, 1]}\n").find("'center'"),
            std::string::npos);
  EXPECT_NE(world_error("  - box: {center: [0, 0, 0], size: [1, 1, 1], yaw_deg: 1e200}\n")
                .find("must be within ±1e5"),
            std::string::npos);
  for (const char* seg : {"1e12", "50000000", "2"})
    EXPECT_NE(world_error(std::string("  - cylinder: {center: [0, 0], radius: 1, height: 1, "
                                      "segments: ") +
                          seg + "}\n")
                  .find("'segments'"),
              std::string::npos)
        << seg;
}
#endif

#ifdef PERAL_HAVE_ODOMETRY
using namespace peral::odometry;

// A ~3e38 m point (finite as a float, from another DDS participant on lidar/points) overflowed
// the double -> float conversion at the end of deskew (undefined behaviour; UBSan's
// float-cast-overflow). It comes out NaN, and the downsampler refuses and counts it.
TEST(HostileDeskew, HugeFinitePointsComeOutRefusedAndCounted) {
  LidarFrame f;
  f.stamp = 10.0;
  f.points = {{Eigen::Vector3f(1, 2, 0.5f), 0.01f, 1},
              {Eigen::Vector3f(3e38f, 0, 0), 0.02f, 1},
              {Eigen::Vector3f(0, -3.4e38f, 3.4e38f), 0.03f, 1},
              {Eigen::Vector3f(2, 0, 0), 0.04f, 1}};
  NavState end;
  end.t = 10.1;
  end.p = Eigen::Vector3d(0.05, 0, 0);
  std::vector<TrajSample> traj = {{10.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0, 1.5),
                                   Eigen::Vector3d(0.1, 0, 0)}};
  for (const bool with_traj : {true, false}) {
    std::vector<Eigen::Vector3f> out;
    deskew(f, with_traj ? traj : std::vector<TrajSample>{}, end, Eigen::Isometry3d::Identity(),
           out);
    ASSERT_EQ(out.size(), f.points.size());  // same order as the frame: nothing moves
    EXPECT_TRUE(out[0].allFinite() && out[3].allFinite()) << with_traj;
    EXPECT_TRUE(out[1].array().isNaN().all()) << out[1].transpose();
    EXPECT_TRUE(out[2].array().isNaN().all()) << out[2].transpose();
    if (!with_traj) {
      EXPECT_EQ(out[0], f.points[0].p);
    }
    VoxelDownsample down(0.4);
    std::vector<std::uint32_t> keep;
    down.apply(out, keep);
    EXPECT_EQ(keep, (std::vector<std::uint32_t>{0, 3}));
    EXPECT_EQ(down.refused(), 2u);  // odometry's points_refused
  }
}
#endif
