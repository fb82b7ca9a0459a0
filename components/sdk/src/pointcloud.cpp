#include "peral/pointcloud.hpp"

#include <cstring>
#include <limits>

namespace peral {
namespace {

constexpr std::uint8_t kFloat32 = 7;
constexpr std::uint64_t kMaxPoints = 50'000'000;  // ~1 GB of PERAL points: far above any real frame

}  // namespace

// Every quantity below is widened to 64 bits before it is added or multiplied: width, height,
// point_step, row_step and offsets are all < 2^32 and n <= kMaxPoints, so no product can wrap.
std::optional<CloudView> CloudView::make(const sensor_msgs::msg::PointCloud2& m, std::string* why) {
  auto reject = [&](std::string text) -> std::optional<CloudView> {
    if (why) *why = std::move(text);
    return std::nullopt;
  };
  const std::uint64_t w = m.width(), h = m.height(), step = m.point_step(), row = m.row_step();
  const std::uint64_t bytes = m.data().size(), n = w * h;
  if (m.is_bigendian()) return reject("big-endian cloud");
  if (n > kMaxPoints) return reject("absurd size " + std::to_string(w) + "x" + std::to_string(h));
  if (n > 0) {
    if (step == 0) return reject("point_step is 0");
    if (h > 1 && row != step * w)
      return reject("row_step " + std::to_string(row) + " disagrees with point_step*width " +
                    std::to_string(step * w) + " (padded rows are not supported)");
    if (h == 1 && row != 0 && row < step * w)
      return reject("row_step " + std::to_string(row) + " shorter than point_step*width " +
                    std::to_string(step * w));
    if (step * n > bytes)
      return reject("data truncated: " + std::to_string(bytes) + " bytes for " + std::to_string(n) +
                    " points of " + std::to_string(step));
  }
  CloudView v;
  const char* names[5] = {"x", "y", "z", "intensity", "t"};
  std::uint32_t* offs[5] = {&v.off_x_, &v.off_y_, &v.off_z_, &v.off_i_, &v.off_t_};
  for (const auto& f : m.fields()) {
    for (int k = 0; k < 5; ++k) {
      if (f.name() != names[k]) continue;
      const std::string field = std::string("field '") + names[k] + "'";
      if (*offs[k] != kAbsent) return reject(field + " appears twice");
      if (f.datatype() != kFloat32 || f.count() != 1)
        return reject(field + " is not a single float32");
      if (static_cast<std::uint64_t>(f.offset()) + sizeof(float) > step && !(n == 0 && step == 0))
        return reject(field + " at offset " + std::to_string(f.offset()) +
                      " lies outside point_step " + std::to_string(step));
      *offs[k] = f.offset();  // < step - 3 < 2^32 - 1, so never kAbsent
    }
  }
  for (int k = 0; k < 3; ++k)
    if (*offs[k] == kAbsent) return reject(std::string("field '") + names[k] + "' missing");
  v.data_ = m.data().data();
  v.n_ = static_cast<std::size_t>(n);
  v.step_ = m.point_step();
  if (v.step_ == sizeof(PointXYZIT) && v.off_x_ == 0 && v.off_y_ == 4 && v.off_z_ == 8 &&
      v.off_i_ == 12 && v.off_t_ == 16 &&
      reinterpret_cast<std::uintptr_t>(v.data_) % alignof(PointXYZIT) == 0)
    v.packed_ = reinterpret_cast<const PointXYZIT*>(v.data_);
  return v;
}

float CloudView::f(std::size_t i, std::uint32_t off) const {
  float out;
  std::memcpy(&out, data_ + i * step_ + off, sizeof(float));
  return out;
}

sensor_msgs::msg::PointCloud2 make_cloud(const std::vector<PointXYZIT>& pts,
                                         const std::string& frame_id, std::int32_t sec,
                                         std::uint32_t nanosec) {
  sensor_msgs::msg::PointCloud2 m;
  m.header().frame_id(frame_id);
  m.header().stamp().sec(sec);
  m.header().stamp().nanosec(nanosec);
  const char* names[5] = {"x", "y", "z", "intensity", "t"};
  std::vector<sensor_msgs::msg::PointField> fields(5);
  for (int k = 0; k < 5; ++k) {
    fields[k].name(names[k]);
    fields[k].offset(4 * k);
    fields[k].datatype(kFloat32);
    fields[k].count(1);
  }
  m.fields(std::move(fields));
  m.height(1);
  m.width(static_cast<std::uint32_t>(pts.size()));
  m.point_step(sizeof(PointXYZIT));
  m.row_step(static_cast<std::uint32_t>(pts.size() * sizeof(PointXYZIT)));
  m.is_bigendian(false);
  m.is_dense(true);
  std::vector<std::uint8_t> data(pts.size() * sizeof(PointXYZIT));
  if (!pts.empty()) std::memcpy(data.data(), pts.data(), data.size());
  m.data(std::move(data));
  return m;
}

std::vector<PointXYZIT> to_points(const CloudView& v) {
  std::vector<PointXYZIT> out(v.size());
  if (v.packed()) {
    std::memcpy(out.data(), v.packed(), v.size() * sizeof(PointXYZIT));
  } else {
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = v.point(i);
  }
  return out;
}

}  // namespace peral
