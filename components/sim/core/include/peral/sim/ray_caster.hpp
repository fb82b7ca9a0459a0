#pragma once
// Embree-backed ray casting against a TriangleMesh. One instance per thread (it owns scratch
// buffers); building it from a mesh takes milliseconds for our worlds.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "peral/sim/triangle_mesh.hpp"

namespace peral::sim {

struct Ray {
  Eigen::Vector3f origin;
  Eigen::Vector3f dir;  ///< unit length
};

struct RayHit {
  float range{std::numeric_limits<float>::infinity()};  ///< [m] +inf when nothing was hit
  float cos_incidence{0};                               ///< |cos| between ray and surface normal
  float reflectivity{0};                                ///< [0..1] of the surface hit
  std::uint32_t primitive{kNoPrimitive};  ///< World::primitives index (label, material, name)
  SurfaceKind kind{SurfaceKind::Object};
  Category category{Category::Furniture};  ///< the primitive's label
  bool hit() const { return range < std::numeric_limits<float>::infinity(); }
};

class RayCaster {
 public:
  /// `include` (optional) selects which surfaces enter the scene (e.g. no ceiling for a top view).
  /// `device_config`: Embree device string; empty = default_device_config().
  explicit RayCaster(const TriangleMesh& mesh, const std::function<bool(SurfaceKind)>& include = {},
                     const std::string& device_config = {});
  /// One build thread, and on x86-64 Embree's kernels pinned to AVX2: Embree otherwise picks
  /// SSE, AVX2 or AVX-512 kernels at run time, and these differ in the last bits of hit distances
  /// (measured on the lab: 10 % of 200k rays AVX2 vs AVX-512, 30 % SSE vs AVX-512, up to 2e-6 m),
  /// which the closed loop turns into different experiment numbers on different CPUs. AVX2
  /// costs ~30 % of coherent casting against AVX-512 here, SSE4.2 2.6x (bench_sim).
  static std::string default_device_config();
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First hits of `rays` within (t_near, t_far]; `hits.size()` must equal `rays.size()`.
  /// `coherent`: neighbouring rays have similar origins and directions (Embree's coherent path).
  void cast(std::span<const Ray> rays, float t_near, float t_far, std::span<RayHit> hits,
            bool coherent = false);
  RayHit cast_one(const Ray& ray, float t_near = 0.f,
                  float t_far = std::numeric_limits<float>::infinity());
  std::size_t triangle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peral::sim
