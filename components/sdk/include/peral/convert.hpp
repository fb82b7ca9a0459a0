#pragma once
// Conversions between messages and Eigen / peral::Time.
#include <builtin_interfaces.h>
#include <geometry_msgs.h>
#include <std_msgs.h>

#include <Eigen/Geometry>

#include "peral/time.hpp"

namespace peral {

inline builtin_interfaces::msg::Time to_msg(Time t) {
  builtin_interfaces::msg::Time m;
  std::int64_t s = t.ns >= 0 ? t.ns / 1000000000 : -((-t.ns + 999999999) / 1000000000);
  m.sec(static_cast<std::int32_t>(s));
  m.nanosec(static_cast<std::uint32_t>(t.ns - s * 1000000000));
  return m;
}
inline Time from_msg(const builtin_interfaces::msg::Time& m) {
  return Time{static_cast<std::int64_t>(m.sec()) * 1000000000 + m.nanosec()};
}
inline std_msgs::msg::Header make_header(Time t, const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp(to_msg(t));
  h.frame_id(frame);
  return h;
}

inline geometry_msgs::msg::Pose to_msg(const Eigen::Isometry3d& T) {
  geometry_msgs::msg::Pose p;
  p.position().x(T.translation().x());
  p.position().y(T.translation().y());
  p.position().z(T.translation().z());
  Eigen::Quaterniond q(T.rotation());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
}
inline Eigen::Isometry3d to_eigen(const geometry_msgs::msg::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
  Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                       p.orientation().z());
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}
inline geometry_msgs::msg::Vector3 to_msg_vec(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline Eigen::Vector3d to_eigen(const geometry_msgs::msg::Vector3& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace peral
