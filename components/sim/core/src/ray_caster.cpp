#include "peral/sim/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace peral::sim {

struct RayCaster::Impl {
  RTCDevice device{nullptr};
  RTCScene scene{nullptr};
  std::vector<Surface> surfaces;   ///< per primID of the single geometry
  std::vector<RTCRayHit> scratch;  ///< reused between calls (RTCRayHit is 16-byte aligned)

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

std::string RayCaster::default_device_config() {
  // One build thread: the machine is shared and our scenes are small; also keeps builds
  // deterministic.
#if defined(__x86_64__) && defined(__GNUC__)
  // AVX2 (with FMA) exists on x86-64 CPUs since 2013; older ones get SSE4.2, whose hits differ
  // from AVX2's in the last bits (tests/sim RayCaster.DefaultDevice...).
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    return "threads=1,set_affinity=0,isa=avx2";
  return "threads=1,set_affinity=0,isa=sse4.2";
#else
  return "threads=1,set_affinity=0";
#endif
}

RayCaster::RayCaster(const TriangleMesh& mesh, const std::function<bool(SurfaceKind)>& include,
                     const std::string& device_config)
    : impl_(std::make_unique<Impl>()) {
  const std::string cfg = device_config.empty() ? default_device_config() : device_config;
  impl_->device = rtcNewDevice(cfg.c_str());
  if (!impl_->device)
    throw std::runtime_error("Embree: rtcNewDevice(\"" + cfg + "\") failed (error " +
                             std::to_string(rtcGetDeviceError(nullptr)) + ")");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  std::vector<std::size_t> keep;
  keep.reserve(mesh.size());
  for (std::size_t i = 0; i < mesh.size(); ++i)
    if (!include || include(mesh.surfaces[i].kind)) keep.push_back(i);
  if (!keep.empty()) {
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), keep.size()));
    impl_->surfaces.reserve(keep.size());
    for (std::size_t j = 0; j < keep.size(); ++j) {
      const auto& t = mesh.triangles[keep[j]];
      for (int k = 0; k < 3; ++k) idx[3 * j + k] = static_cast<unsigned>(t[k]);
      impl_->surfaces.push_back(mesh.surfaces[keep[j]]);
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(impl_->scene);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::size_t RayCaster::triangle_count() const {
  return impl_->surfaces.size();
}

void RayCaster::cast(std::span<const Ray> rays, float t_near, float t_far, std::span<RayHit> hits,
                     bool coherent) {
  constexpr std::size_t kChunk =
      1024;  // stream size: large enough for Embree's stream path, fits L1/L2
  auto& buf = impl_->scratch;
  buf.resize(std::min(kChunk, rays.size()));
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (std::size_t base = 0; base < rays.size(); base += kChunk) {
    const std::size_t n = std::min(kChunk, rays.size() - base);
    for (std::size_t i = 0; i < n; ++i) {
      const Ray& r = rays[base + i];
      RTCRayHit& h = buf[i];
      h.ray.org_x = r.origin.x();
      h.ray.org_y = r.origin.y();
      h.ray.org_z = r.origin.z();
      h.ray.dir_x = r.dir.x();
      h.ray.dir_y = r.dir.y();
      h.ray.dir_z = r.dir.z();
      h.ray.tnear = t_near;
      h.ray.tfar = t_far;
      h.ray.time = 0.f;
      h.ray.mask = 0xFFFFFFFFu;
      h.ray.id = static_cast<unsigned>(i);
      h.ray.flags = 0;
      h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      h.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(impl_->scene, &ctx, buf.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) {
      const RTCRayHit& h = buf[i];
      RayHit& out = hits[base + i];
      if (h.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        out = RayHit{};
        continue;
      }
      const Surface& s = impl_->surfaces[h.hit.primID];
      const Eigen::Vector3f ng(h.hit.Ng_x, h.hit.Ng_y, h.hit.Ng_z);
      const float nn = ng.norm();
      out.range = h.ray.tfar;
      out.cos_incidence = nn > 0 ? std::abs(ng.dot(rays[base + i].dir)) / nn : 0.f;
      out.reflectivity = s.reflectivity;
      out.kind = s.kind;
      out.category = s.category;
      out.primitive = s.primitive;
    }
  }
}

RayHit RayCaster::cast_one(const Ray& ray, float t_near, float t_far) {
  RayHit h;
  cast(std::span<const Ray>(&ray, 1), t_near, t_far, std::span<RayHit>(&h, 1));
  return h;
}

}  // namespace peral::sim
