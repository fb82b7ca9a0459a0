#pragma once
// PERAL's PointCloud2 layout and a typed, zero-copy, bounds-checked view of it.
// Layout: x, y, z, intensity, t (all float32); t = offset [s] from header.stamp.
#include <sensor_msgs.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace peral {

struct PointXYZIT {
  float x, y, z;
  float intensity;
  float t;  ///< [s] offset from the frame stamp
};
static_assert(sizeof(PointXYZIT) == 20);

/// Read-only view; `make` validates the message once, then access is unchecked and fast.
class CloudView {
 public:
  /// nullopt with `why` filled when fields are missing/mistyped/duplicated, any offset, size, step
  /// or count is inconsistent (all checked in 64-bit arithmetic, so no value can wrap), or data is
  /// short. Total: every PointCloud2 either yields a view whose accesses stay inside `data` or
  /// nullopt.
  static std::optional<CloudView> make(const sensor_msgs::msg::PointCloud2& msg,
                                       std::string* why = nullptr);

  std::size_t size() const { return n_; }
  bool has_time() const { return off_t_ != kAbsent; }
  bool has_intensity() const { return off_i_ != kAbsent; }
  Eigen::Vector3f xyz(std::size_t i) const { return {f(i, off_x_), f(i, off_y_), f(i, off_z_)}; }
  float intensity(std::size_t i) const { return has_intensity() ? f(i, off_i_) : 0.f; }
  float time(std::size_t i) const { return has_time() ? f(i, off_t_) : 0.f; }
  PointXYZIT point(std::size_t i) const {
    auto p = xyz(i);
    return {p.x(), p.y(), p.z(), intensity(i), time(i)};
  }
  /// Non-null when the message uses exactly the PERAL layout (then this is the whole array).
  const PointXYZIT* packed() const { return packed_; }

 private:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;  ///< no such field (never a valid offset)
  float f(std::size_t i, std::uint32_t off) const;
  const std::uint8_t* data_{nullptr};
  std::size_t n_{0};
  std::uint32_t step_{0};
  std::uint32_t off_x_{kAbsent}, off_y_{kAbsent}, off_z_{kAbsent}, off_i_{kAbsent}, off_t_{kAbsent};
  const PointXYZIT* packed_{nullptr};
};

/// Build a PERAL-layout PointCloud2 (height 1, dense) from points.
sensor_msgs::msg::PointCloud2 make_cloud(const std::vector<PointXYZIT>& pts,
                                         const std::string& frame_id, std::int32_t sec,
                                         std::uint32_t nanosec);
/// Convenience: copy a view into a vector.
std::vector<PointXYZIT> to_points(const CloudView& v);

}  // namespace peral
