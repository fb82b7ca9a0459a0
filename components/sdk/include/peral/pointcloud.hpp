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
  /// nullopt with `why` filled when fields are missing/mistyped, sizes disagree or data is short.
  static std::optional<CloudView> make(const sensor_msgs::msg::PointCloud2& msg, std::string* why = nullptr);

  std::size_t size() const { return n_; }
  bool has_time() const { return off_t_ >= 0; }
  bool has_intensity() const { return off_i_ >= 0; }
  Eigen::Vector3f xyz(std::size_t i) const { return {f(i, off_x_), f(i, off_y_), f(i, off_z_)}; }
  float intensity(std::size_t i) const { return off_i_ >= 0 ? f(i, off_i_) : 0.f; }
  float time(std::size_t i) const { return off_t_ >= 0 ? f(i, off_t_) : 0.f; }
  PointXYZIT point(std::size_t i) const {
    auto p = xyz(i);
    return {p.x(), p.y(), p.z(), intensity(i), time(i)};
  }
  /// Non-null when the message uses exactly the PERAL layout (then this is the whole array).
  const PointXYZIT* packed() const { return packed_; }

 private:
  float f(std::size_t i, int off) const;
  const std::uint8_t* data_{nullptr};
  std::size_t n_{0};
  std::uint32_t step_{0};
  int off_x_{-1}, off_y_{-1}, off_z_{-1}, off_i_{-1}, off_t_{-1};
  const PointXYZIT* packed_{nullptr};
};

/// Build a PERAL-layout PointCloud2 (height 1, dense) from points.
sensor_msgs::msg::PointCloud2 make_cloud(const std::vector<PointXYZIT>& pts, const std::string& frame_id,
                                         std::int32_t sec, std::uint32_t nanosec);
/// Convenience: copy a view into a vector.
std::vector<PointXYZIT> to_points(const CloudView& v);

}  // namespace peral
