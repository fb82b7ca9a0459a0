#include "peral/pointcloud.hpp"

#include <cstring>
#include <limits>

namespace peral {
namespace {

constexpr std::uint8_t kFloat32 = 7;

// Offset of a float32 field with count 1, or -1 when absent; -2 when present but mistyped.
int field_offset(const sensor_msgs::msg::PointCloud2& m, const char* name) {
  for (const auto& f : m.fields()) {
    if (f.name() != name) continue;
    if (f.datatype() != kFloat32 || f.count() != 1) return -2;
    return static_cast<int>(f.offset());
  }
  return -1;
}

bool fail(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

}  // namespace

std::optional<CloudView> CloudView::make(const sensor_msgs::msg::PointCloud2& m, std::string* why) {
  CloudView v;
  const std::uint64_t n = static_cast<std::uint64_t>(m.width()) * m.height();
  if (m.is_bigendian()) return fail(why, "big-endian cloud"), std::nullopt;
  if (n > 50'000'000ULL) return fail(why, "absurd size " + std::to_string(m.width()) + "x" + std::to_string(m.height())), std::nullopt;
  if (m.point_step() == 0 && n > 0) return fail(why, "point_step is 0"), std::nullopt;
  if (m.height() > 1 && static_cast<std::uint64_t>(m.row_step()) != static_cast<std::uint64_t>(m.point_step()) * m.width())
    return fail(why, "row_step disagrees with point_step*width"), std::nullopt;
  if (static_cast<std::uint64_t>(m.point_step()) * n > m.data().size())
    return fail(why, "data truncated: " + std::to_string(m.data().size()) + " bytes for " + std::to_string(n) +
                         " points of " + std::to_string(m.point_step())),
           std::nullopt;
  const char* names[5] = {"x", "y", "z", "intensity", "t"};
  int* offs[5] = {&v.off_x_, &v.off_y_, &v.off_z_, &v.off_i_, &v.off_t_};
  for (int k = 0; k < 5; ++k) {
    int o = field_offset(m, names[k]);
    if (o == -2) return fail(why, std::string("field '") + names[k] + "' is not a single float32"), std::nullopt;
    if (o >= 0 && static_cast<std::uint64_t>(o) + 4 > m.point_step())
      return fail(why, std::string("field '") + names[k] + "' lies outside point_step"), std::nullopt;
    if (o == -1 && k < 3) return fail(why, std::string("field '") + names[k] + "' missing"), std::nullopt;
    *offs[k] = o;
  }
  v.data_ = m.data().data();
  v.n_ = static_cast<std::size_t>(n);
  v.step_ = m.point_step();
  if (v.step_ == sizeof(PointXYZIT) && v.off_x_ == 0 && v.off_y_ == 4 && v.off_z_ == 8 && v.off_i_ == 12 &&
      v.off_t_ == 16 && reinterpret_cast<std::uintptr_t>(v.data_) % alignof(PointXYZIT) == 0)
    v.packed_ = reinterpret_cast<const PointXYZIT*>(v.data_);
  return v;
}

float CloudView::f(std::size_t i, int off) const {
  float out;
  std::memcpy(&out, data_ + i * step_ + off, sizeof(float));
  return out;
}

sensor_msgs::msg::PointCloud2 make_cloud(const std::vector<PointXYZIT>& pts, const std::string& frame_id,
                                         std::int32_t sec, std::uint32_t nanosec) {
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
