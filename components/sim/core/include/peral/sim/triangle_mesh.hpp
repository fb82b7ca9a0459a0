#pragma once
// A triangle soup with per-triangle surface attributes: what the ray caster is built from.
// Builders for the world primitives (box, cylinder, ramp, quad, capsule-ish sphere) live here
// so the world loader stays a schema parser.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "peral/sim/material.hpp"

namespace peral::sim {

/// What a surface is; used to filter (the preview hides the ceiling) and to shade.
enum class SurfaceKind : std::uint8_t { Floor, Ceiling, Wall, Object, Ramp, Dummy, Mesh };

/// No world primitive (a mesh loaded on its own, a test triangle).
constexpr std::uint32_t kNoPrimitive = 0xFFFFFFFFu;

struct Surface {
  SurfaceKind kind{SurfaceKind::Object};
  float reflectivity{0.5f};  ///< [0..1] diffuse (Lambertian) reflectivity at 905 nm
  Category category{Category::Furniture};
  std::uint32_t primitive{kNoPrimitive};  ///< index into World::primitives
};

class TriangleMesh {
 public:
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i>
      triangles;                  ///< indices into vertices, counter-clockwise seen from outside
  std::vector<Surface> surfaces;  ///< one per triangle

  std::size_t size() const { return triangles.size(); }
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                    Surface s);
  void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                const Eigen::Vector3f& d, Surface s);
  /// Axis-aligned in `pose` (box centre at pose.translation()), size = full extents [m].
  void add_box(const Eigen::Isometry3f& pose, const Eigen::Vector3f& size, Surface s);
  /// Vertical cylinder: axis along pose z, from z=0 to z=height in the pose frame.
  void add_cylinder(const Eigen::Isometry3f& pose, float radius, float height, int segments,
                    Surface s);
  /// UV sphere (for the dummy's head), `rings` >= 2.
  void add_sphere(const Eigen::Vector3f& centre, float radius, int segments, int rings, Surface s);
  /// Wedge rising along pose +x from z=0 at x=0 to z=length*tan(angle) at x=length; width along y.
  void add_ramp(const Eigen::Isometry3f& pose, float length, float width, float angle_rad,
                Surface s);
  /// Append another mesh transformed by `pose`, with surface `s` for all its triangles.
  void append(const TriangleMesh& other, const Eigen::Isometry3f& pose, float scale, Surface s);
  /// Axis-aligned bounds of all vertices (empty mesh: min > max).
  Eigen::AlignedBox3f bounds() const;
};

/// Load an OBJ (v/f, polygons fan-triangulated) or ASCII PLY (vertex/face) file.
/// Returns false with `why` filled on any problem (missing file, bad index, unsupported format).
bool load_mesh_file(const std::string& path, TriangleMesh& out, std::string* why);

}  // namespace peral::sim
