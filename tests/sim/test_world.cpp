// World files: the shipped worlds load and match their description; bad files give a clear
// error with file and line, never a crash.
#include <unistd.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "peral/sim/ray_caster.hpp"
#include "peral/sim/world.hpp"

using namespace peral::sim;
namespace fs = std::filesystem;

namespace {
std::string error_of(const std::string& yaml, const std::string& name = "bad.yaml") {
  const fs::path dir =
      fs::temp_directory_path() / ("peral_sim_world_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << yaml;
  try {
    (void)World::load(p.string());
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(World, ShippedWorldsLoad) {
  for (const char* name : {"lab", "corridor", "tactical"}) {
    const std::string path = World::resolve(name);
    ASSERT_FALSE(path.empty()) << name;
    const World w = World::load(path);
    EXPECT_EQ(w.name, name);
    EXPECT_GE(w.stations.size(), 3u) << name;
    EXPECT_GT(w.mesh.size(), 50u) << name;
    RayCaster rc(w.mesh);
    // The start pose is on free floor: straight down hits the floor at z = 0.
    const RayHit h =
        rc.cast_one({Eigen::Vector3f(float(w.start.x), float(w.start.y), 0.3f), {0, 0, -1}});
    ASSERT_TRUE(h.hit()) << name;
    EXPECT_NEAR(h.range, 0.3, 1e-4) << name;
  }
  const World lab = World::load(World::resolve("lab"));
  EXPECT_NEAR(lab.floor_extent.sizes().x(), 8.0, 0.5);
  EXPECT_NEAR(lab.floor_extent.sizes().y(), 6.0, 0.5);
  const World cor = World::load(World::resolve("corridor"));
  EXPECT_GE(cor.floor_extent.sizes().x(), 30.0);
  EXPECT_LE(cor.floor_extent.sizes().y(), 3.0);  // 2 m between the walls, floor runs under them
  const World tac = World::load(World::resolve("tactical"));
  ASSERT_TRUE(tac.dummy.has_value());
  EXPECT_NEAR(tac.dummy->extent.x(), 1.68, 0.1);
  EXPECT_LT(tac.dummy->extent.z(), 0.3);
  ASSERT_EQ(tac.ramps.size(), 1u);
  EXPECT_NEAR(tac.ramps[0].angle, 14 * M_PI / 180, 1e-9);
}

TEST(World, DummyGeometryMatchesItsTruePose) {
  const World w = World::load(World::resolve("tactical"));
  RayCaster rc(w.mesh);
  const auto& d = *w.dummy;
  // Straight down onto the torso hits the dummy ~0.2 m above the floor.
  const Eigen::Vector3d c =
      d.centroid + Eigen::Vector3d(std::cos(d.pose.yaw), std::sin(d.pose.yaw), 0) * 0.3;
  const RayHit h = rc.cast_one({Eigen::Vector3f(float(c.x()), float(c.y()), 2.f), {0, 0, -1}});
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.kind, SurfaceKind::Dummy);
  EXPECT_NEAR(2.0 - h.range, 0.22, 0.02);
}

TEST(World, UnknownPrimitiveNamesFileAndLine) {
  const std::string e = error_of(
      "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - box: {center: [0, 0, 0], size: [1, 1, "
      "1]}\n  - pyramid: {center: [0, 0]}\n");
  EXPECT_NE(e.find("bad.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("pyramid"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown primitive"), std::string::npos) << e;
}

TEST(World, NegativeSizeNamesFileLineAndKey) {
  const std::string e = error_of(
      "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - box:\n      center: [0, 0, 0]\n      "
      "size: [1, -2, 1]\n");
  EXPECT_NE(e.find("bad.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("'size'"), std::string::npos) << e;
  EXPECT_NE(e.find("negative"), std::string::npos) << e;
  const std::string r = error_of(
      "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - cylinder: {center: [0, 0], radius: "
      "-0.1, height: 1}\n");
  EXPECT_NE(r.find("bad.yaml:4"), std::string::npos) << r;
  EXPECT_NE(r.find("radius"), std::string::npos) << r;
}

TEST(World, MissingMeshFileNamesFileLineAndPath) {
  const std::string e = error_of(
      "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - mesh: {file: nowhere/chair.obj}\n");
  EXPECT_NE(e.find("bad.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("nowhere/chair.obj"), std::string::npos) << e;
}

TEST(World, OtherMistakesAreReportedNotCrashed) {
  // Syntax error, unknown key, wrong type, missing floor, missing required key, bad station.
  const std::vector<std::pair<std::string, std::string>> cases{
      {"name: x\nfloor: {x: [0, 1], y: [0, 1]\n", "bad.yaml:"},
      {"name: x\nflor: {x: [0, 1], y: [0, 1]}\n", "'world.flor'"},
      {"name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - box: {center: [0, 0, 0], size: [a, "
       "1, 1]}\n",
       "bad.yaml:4"},
      {"name: x\nobjects: []\n", "'floor'"},
      {"name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - wall: {from: [0, 0]}\n", "'to'"},
      {"name: x\nfloor: {x: [0, 1], y: [0, 1]}\nstations:\n  - [1, 2]\n", "bad.yaml:4"},
      {"name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - box: {center: [0, 0, 0], size: [1, "
       "1, 1], colour: red}\n",
       "colour"},
      {"- just\n- a list\n", "bad.yaml"},
  };
  for (const auto& [yaml, needle] : cases) {
    const std::string e = error_of(yaml);
    EXPECT_NE(e.find(needle), std::string::npos) << "for:\n" << yaml << "\ngot: " << e;
  }
  EXPECT_THROW((void)World::load("/nonexistent/world.yaml"), WorldError);
}

TEST(World, LoadsObjAndPlyMeshes) {
  const fs::path dir =
      fs::temp_directory_path() / ("peral_sim_world_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "tri.ply")
      << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  std::ofstream(dir / "m.yaml")
      << "name: m\nfloor: {x: [-5, 5], y: [-5, 5]}\nobjects:\n"
         "  - mesh: {file: tri.ply, position: [0, 0, 1], scale: 2}\n"
         "  - mesh: {file: " +
             (fs::path(PERAL_SOURCE_DIR) / "config/worlds/meshes/trolley.obj").string() + "}\n";
  const World w = World::load((dir / "m.yaml").string());
  RayCaster rc(w.mesh);
  const RayHit h = rc.cast_one({Eigen::Vector3f(1.5f, 1.5f, 3.f), {0, 0, -1}});
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.range, 2.0, 1e-4);
  EXPECT_EQ(h.kind, SurfaceKind::Mesh);
}

TEST(World, EveryTriangleBelongsToOneLabelledPrimitive) {
  for (const char* name : {"lab", "corridor", "tactical"}) {
    const World w = World::load(World::resolve(name));
    ASSERT_FALSE(w.primitives.empty()) << name;
    std::size_t covered = 0;
    for (const auto& p : w.primitives) {
      EXPECT_EQ(w.primitive(p.id), &p);
      EXPECT_GT(p.triangle_count, 0u) << name << " " << p.name;
      EXPECT_GE(p.reflectivity, 0.f);
      EXPECT_LE(p.reflectivity, 1.f);
      for (std::size_t t = p.first_triangle; t < p.first_triangle + p.triangle_count; ++t) {
        ASSERT_EQ(w.mesh.surfaces[t].primitive, p.id) << name << " " << p.name;
        ASSERT_EQ(w.mesh.surfaces[t].category, p.category);
        ASSERT_EQ(w.mesh.surfaces[t].reflectivity, p.reflectivity);
      }
      covered += p.triangle_count;
    }
    EXPECT_EQ(covered, w.mesh.size()) << name;
    EXPECT_EQ(w.primitive(kNoPrimitive), nullptr);
  }
}

TEST(World, HitsReportPrimitiveLabelAndReflectivity) {
  const World w = World::load(World::resolve("tactical"));
  RayCaster rc(w.mesh);
  // Floor under the start, ceiling above it, the dummy's torso, the ramp's slope.
  const Eigen::Vector3f s(float(w.start.x), float(w.start.y), 1.f);
  const RayHit fl = rc.cast_one({s, {0, 0, -1}});
  ASSERT_TRUE(fl.hit());
  EXPECT_EQ(fl.category, Category::Floor);
  EXPECT_EQ(w.primitive(fl.primitive)->type, "floor");
  EXPECT_EQ(w.primitive(fl.primitive)->material, Material::Concrete);
  EXPECT_FLOAT_EQ(fl.reflectivity, default_reflectivity(Material::Concrete));
  const RayHit ce = rc.cast_one({s, {0, 0, 1}});
  ASSERT_TRUE(ce.hit());
  EXPECT_EQ(ce.category, Category::Ceiling);
  const auto& d = *w.dummy;
  const Eigen::Vector3d c =
      d.centroid + Eigen::Vector3d(std::cos(d.pose.yaw), std::sin(d.pose.yaw), 0) * 0.3;
  const RayHit du = rc.cast_one({Eigen::Vector3f(float(c.x()), float(c.y()), 2.f), {0, 0, -1}});
  ASSERT_TRUE(du.hit());
  EXPECT_EQ(du.category, Category::Target);
  EXPECT_EQ(w.primitive(du.primitive)->material, Material::SkinClothing);
  const auto& r = w.ramps.at(0);
  const RayHit ra =
      rc.cast_one({Eigen::Vector3f(float(r.foot.x + 1.0), float(r.foot.y), 2.f), {0, 0, -1}});
  ASSERT_TRUE(ra.hit());
  EXPECT_EQ(ra.category, Category::Floor);
  EXPECT_EQ(w.primitive(ra.primitive)->type, "ramp");
}

TEST(World, MaterialCategoryDefaultsAndOverrides) {
  const fs::path dir =
      fs::temp_directory_path() / ("peral_sim_world_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "labels.yaml")
      << "name: labels\nfloor: {x: [-5, 5], y: [-5, 5]}\nceiling: {height: 2.5, material: "
         "wood}\nobjects:\n"
         "  - box: {center: [1, 0, 0.1], size: [0.4, 0.4, 0.2]}\n"  // low: top 0.2 m
         "  - box: {center: [2, 0, 0.5], size: [0.4, 0.4, 1.0], material: metal}\n"  // furniture
         "  - box: {center: [3, 0, 0.1], size: [0.4, 0.4, 0.2], category: target, reflectivity: "
         "0.9}\n"
         "  - table: {center: [-2, 0], size: [1, 1], name: desk}\n";
  const World w = World::load((dir / "labels.yaml").string());
  ASSERT_EQ(w.primitives.size(), 6u);  // floor, ceiling, 3 boxes, table
  EXPECT_EQ(w.primitives[0].category, Category::Floor);
  EXPECT_EQ(w.primitives[0].material, Material::Floor);
  EXPECT_EQ(w.primitives[1].category, Category::Ceiling);
  EXPECT_FLOAT_EQ(w.primitives[1].reflectivity, default_reflectivity(Material::Wood));
  EXPECT_EQ(w.primitives[2].category, Category::LowObject);
  EXPECT_EQ(w.primitives[2].material, Material::Wood);
  EXPECT_EQ(w.primitives[3].category, Category::Furniture);
  EXPECT_FLOAT_EQ(w.primitives[3].reflectivity, default_reflectivity(Material::Metal));
  EXPECT_EQ(w.primitives[4].category, Category::Target);
  EXPECT_FLOAT_EQ(w.primitives[4].reflectivity, 0.9f);
  EXPECT_EQ(w.primitives[5].name, "desk");
  EXPECT_EQ(w.primitives[5].category, Category::Furniture);
  EXPECT_NEAR(w.primitives[5].bounds.max().z(), 0.75, 1e-6);
  EXPECT_EQ(w.primitives[2].name, "box_2");
  for (int c = 0; c < kCategoryCount; ++c)
    EXPECT_EQ(parse_category(to_string(Category(c))), Category(c));
  for (int m = 0; m < kMaterialCount; ++m)
    EXPECT_EQ(parse_material(to_string(Material(m))), Material(m));
}

TEST(World, UnknownMaterialOrCategoryListsTheValidOnes) {
  const std::string m = error_of(
      "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - box: {center: [0, 0, 0], size: [1, 1, "
      "1], material: glass}\n");
  EXPECT_NE(m.find("bad.yaml:4"), std::string::npos) << m;
  EXPECT_NE(m.find("'material'"), std::string::npos) << m;
  EXPECT_NE(m.find("skin_clothing"), std::string::npos) << m;
  const std::string c = error_of("name: x\nfloor: {x: [0, 1], y: [0, 1], category: lawn}\n");
  EXPECT_NE(c.find("bad.yaml:2"), std::string::npos) << c;
  EXPECT_NE(c.find("low_object"), std::string::npos) << c;
}
