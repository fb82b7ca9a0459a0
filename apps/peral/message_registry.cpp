#include "message_registry.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>
#include <sstream>

#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"

namespace peral::cli {
namespace {

std::string stamp(const std_msgs::msg::Header& h) {
  std::ostringstream o;
  o << "header: {stamp: " << h.stamp().sec() << "."
    << std::to_string(1000000000u + h.stamp().nanosec()).substr(1) << ", frame_id: '"
    << h.frame_id() << "'}\n";
  return o.str();
}
std::string pose(const geometry_msgs::msg::Pose& p) {
  std::ostringstream o;
  o << "{position: [" << p.position().x() << ", " << p.position().y() << ", " << p.position().z()
    << "], orientation: [" << p.orientation().x() << ", " << p.orientation().y() << ", "
    << p.orientation().z() << ", " << p.orientation().w() << "]}";
  return o.str();
}
template <class T>
std::string serialized_size(const void* m) {
  typename MessageTraits<T>::PubSubType t;
  return "serialized_bytes: " +
         std::to_string(t.getSerializedSizeProvider(const_cast<void*>(m))()) + "\n";
}

template <class T>
std::string print(const void* vm);

template <>
std::string print<peral::msg::WheelCommand>(const void* vm) {
  auto& m = *static_cast<const peral::msg::WheelCommand*>(vm);
  std::ostringstream o;
  o << stamp(m.header()) << "left: " << m.left() << "\nright: " << m.right()
    << "\nmode: " << int(m.mode()) << "\n";
  return o.str();
}
template <>
std::string print<nav_msgs::msg::Odometry>(const void* vm) {
  auto& m = *static_cast<const nav_msgs::msg::Odometry*>(vm);
  std::ostringstream o;
  o << stamp(m.header()) << "child_frame_id: " << m.child_frame_id()
    << "\npose: " << pose(m.pose().pose()) << "\ntwist: {linear: ["
    << m.twist().twist().linear().x() << ", " << m.twist().twist().linear().y() << ", "
    << m.twist().twist().linear().z() << "], angular: [" << m.twist().twist().angular().x() << ", "
    << m.twist().twist().angular().y() << ", " << m.twist().twist().angular().z() << "]}\n";
  return o.str();
}
template <>
std::string print<peral::msg::MapStats>(const void* vm) {
  auto& m = *static_cast<const peral::msg::MapStats*>(vm);
  std::ostringstream o;
  o << stamp(m.header()) << "resolution: " << m.resolution()
    << "\noccupied_voxels: " << m.occupied_voxels() << "\nfree_voxels: " << m.free_voxels()
    << "\nreference_voxels: " << m.reference_voxels() << "\ncompleteness: " << m.completeness()
    << "\ncompleteness_near_ground: " << m.completeness_near_ground()
    << "\nmemory_bytes: " << m.memory_bytes() << "\nframes_inserted: " << m.frames_inserted()
    << "\n";
  return o.str();
}
template <>
std::string print<peral::msg::Diagnostics>(const void* vm) {
  auto& m = *static_cast<const peral::msg::Diagnostics*>(vm);
  std::ostringstream o;
  o << stamp(m.header()) << "component: " << m.component() << "\nlevel: " << int(m.level())
    << "\ntext: '" << m.text() << "'\ncounters: {";
  for (std::size_t i = 0; i < m.counters().size(); ++i)
    o << (i ? ", " : "") << m.counters()[i].name() << ": " << m.counters()[i].value();
  o << "}\n";
  return o.str();
}
template <>
std::string print<peral::msg::GroundTargets>(const void* vm) {
  auto& m = *static_cast<const peral::msg::GroundTargets*>(vm);
  std::ostringstream o;
  o << stamp(m.header()) << "targets:\n";
  for (auto& t : m.targets())
    o << "  - {id: " << t.id() << ", position: [" << t.position().x() << ", " << t.position().y()
      << ", " << t.position().z() << "], extent: [" << t.extent().x() << ", " << t.extent().y()
      << ", " << t.extent().z() << "], confidence: " << t.confidence()
      << ", confirmed: " << (t.confirmed() ? "true" : "false")
      << ", retracted: " << (t.retracted() ? "true" : "false") << "}\n";
  return o.str();
}
template <>
std::string print<peral::msg::Clock>(const void* vm) {
  auto& m = *static_cast<const peral::msg::Clock*>(vm);
  return "clock: " + std::to_string(m.clock().sec()) + "." +
         std::to_string(1000000000u + m.clock().nanosec()).substr(1) + "\n";
}
template <>
std::string print<peral::msg::Blob>(const void* vm) {
  auto& m = *static_cast<const peral::msg::Blob*>(vm);
  return stamp(m.header()) + "seq: " + std::to_string(m.seq()) +
         "\nbytes: " + std::to_string(m.data().size()) + "\n";
}
template <>
std::string print<sensor_msgs::msg::PointCloud2>(const void* vm) {
  auto& m = *static_cast<const sensor_msgs::msg::PointCloud2*>(vm);
  std::string why;
  auto v = CloudView::make(m, &why);
  std::ostringstream o;
  o << stamp(m.header()) << "points: " << (static_cast<std::uint64_t>(m.width()) * m.height())
    << "\npoint_step: " << m.point_step() << "\nvalid: " << (v ? "true" : "false (" + why + ")")
    << "\n";
  return o.str();
}
template <>
std::string print<peral::msg::PlannerStatus>(const void* vm) {
  auto& m = *static_cast<const peral::msg::PlannerStatus*>(vm);
  return stamp(m.header()) + "state: " + std::to_string(m.state()) + "\ntext: '" + m.text() + "'\n";
}
template <>
std::string print<peral::msg::GroundTruth>(const void* vm) {
  auto& m = *static_cast<const peral::msg::GroundTruth*>(vm);
  std::ostringstream o;
  o << stamp(m.header()) << "robot: " << pose(m.robot()) << "\nlidar: " << pose(m.lidar())
    << "\nunit_pitch: " << m.unit_pitch() << "\nunit_roll: " << m.unit_roll()
    << "\nmotor_power: " << m.motor_power() << "\n";
  return o.str();
}
template <class T>
std::string print(const void* vm) {
  return serialized_size<T>(vm);
}

template <class T>
MessageType entry() {
  typename MessageTraits<T>::PubSubType t;
  return {&type_ops<T>(), t.getName(), &print<T>};
}

}  // namespace

const std::vector<MessageType>& message_types() {
  static const std::vector<MessageType> all = [] {
    std::vector<MessageType> v;
    AllMessages::for_each([&](auto t) { v.push_back(entry<typename decltype(t)::type>()); });
    return v;
  }();
  return all;
}

const MessageType* find_message_type(const std::string& name) {
  for (auto& m : message_types())
    if (m.dds_name == name || m.ops->name == name) return &m;
  return nullptr;
}

}  // namespace peral::cli
