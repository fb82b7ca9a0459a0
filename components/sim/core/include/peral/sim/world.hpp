#pragma once
// A simulated world: the triangle scene plus what experiments need to know about it
// (start pose, tripod stations for the reference scan, the lying dummy's true pose, ramps).
// Schema: config/worlds/README.md. Loading errors name file, line and key.
#include <Eigen/Geometry>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "peral/sim/material.hpp"
#include "peral/sim/triangle_mesh.hpp"

namespace peral::sim {

/// A world file problem: "FILE:LINE: key 'K': why".
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Pose2D {
  double x{0}, y{0};
  double yaw{0};  ///< [rad]
};

/// Ground-truth of the lying human dummy (for detection metrics).
struct DummyInfo {
  Pose2D pose;                                        ///< body axis along yaw, centre of the body
  Eigen::Vector3d centroid{Eigen::Vector3d::Zero()};  ///< [m] world, centre of its bounding box
  Eigen::Vector3d extent{Eigen::Vector3d::Zero()};    ///< [m] length, width, height
};

struct RampInfo {
  Pose2D foot;       ///< foot of the ramp (centre of the low edge), rising along yaw
  double length{0};  ///< [m] horizontal
  double width{0};   ///< [m]
  double angle{0};   ///< [rad]
};

/// One entry of the world file (the floor, the ceiling, the boundary walls, each object): what a
/// ray hit on it is (RayHit::primitive indexes World::primitives).
struct WorldPrimitive {
  std::uint32_t id{0};  ///< index in World::primitives (= Surface::primitive of its triangles)
  std::string type;  ///< floor, ceiling, boundary_walls, box, cylinder, wall, table, chair, ramp,
                     ///< mesh, dummy
  std::string name;  ///< the YAML `name`, else "<type>_<id>"
  Category category{Category::Furniture};
  Material material{Material::Wood};
  float reflectivity{0};       ///< [0..1] material default or the YAML override
  Eigen::AlignedBox3d bounds;  ///< [m] world frame, of its triangles
  std::size_t first_triangle{0}, triangle_count{0};  ///< its triangles in World::mesh
};

/// Objects whose top is at most this high default to category low_object [m].
constexpr double kLowObjectHeight = 0.3;

class World {
 public:
  /// Parse a world file; throws WorldError naming file and line.
  static World load(const std::string& path);
  /// Parse YAML text; `source_name` is used in error messages, `base_dir` resolves mesh paths.
  static World parse(const std::string& yaml_text, const std::string& source_name,
                     const std::string& base_dir);
  /// Resolve "lab" / "lab.yaml" / a path: absolute, relative to `config_dir`, relative to cwd,
  /// then PERAL_SOURCE_DIR/config/worlds. Returns "" when nothing exists.
  static std::string resolve(const std::string& name_or_path, const std::string& config_dir = "");

  std::string name;
  std::string source;
  TriangleMesh mesh;
  Pose2D start;
  std::vector<Eigen::Vector3d> stations;  ///< [m] scanner head positions
  std::optional<DummyInfo> dummy;
  std::vector<RampInfo> ramps;
  std::vector<WorldPrimitive>
      primitives;  ///< in file order: floor, ceiling, boundary walls, objects
  /// The primitive a ray hit belongs to; nullptr for kNoPrimitive or an out-of-range id.
  const WorldPrimitive* primitive(std::uint32_t id) const {
    return id < primitives.size() ? &primitives[id] : nullptr;
  }
  Eigen::AlignedBox2d floor_extent;  ///< [m] x/y bounds of the floor
  double ceiling_height{0};          ///< [m] 0 = open
};

}  // namespace peral::sim
