#include "peral/recording/recordable_types.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include "peral/msgs.hpp"

namespace peral::recording {
namespace {

std::string ros2_name(std::string cpp) {
  for (std::size_t p; (p = cpp.find("::")) != std::string::npos;) cpp.replace(p, 2, "/");
  return cpp;
}

template <class T>
RecordableType entry() {
  using PS = typename MessageTraits<T>::PubSubType;
  RecordableType r;
  r.ops = &type_ops<T>();
  r.ros2_name = ros2_name(MessageTraits<T>::name);
  r.dds_name = PS().getName();
  r.to_cdr = [](const void* msg, std::vector<std::uint8_t>& out) {
    PS ps;
    void* m = const_cast<void*>(msg);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(ps.getSerializedSizeProvider(m)());
    if (!ps.serialize(m, &payload)) return false;
    out.assign(payload.data, payload.data + payload.length);
    return true;
  };
  r.from_cdr = [](const std::uint8_t* data, std::size_t size) -> std::shared_ptr<const void> {
    if (size < 4 || size > 0xFFFFFFFFu) return nullptr;
    PS ps;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
    std::copy(data, data + size, payload.data);
    payload.length = static_cast<std::uint32_t>(size);
    auto msg = std::make_shared<T>();
    try {
      if (!ps.deserialize(&payload, msg.get())) return nullptr;
    } catch (...) {  // Fast CDR throws on a buffer that ends early
      return nullptr;
    }
    return msg;
  };
  r.advertise = [](Context& ctx, const std::string& topic, const Qos& qos) -> ErasedPublish {
    auto pub = std::make_shared<Publisher<T>>(ctx.publish<T>(topic, qos));
    return [pub](std::shared_ptr<const void> m) {
      pub->publish(std::static_pointer_cast<const T>(std::move(m)));
    };
  };
  r.subscribe = [](Context& ctx, const std::string& topic, const Qos& qos,
                   detail::ErasedCallback cb) {
    ctx.subscribe<T>(
        topic, [cb = std::move(cb)](const std::shared_ptr<const T>& m) { cb(m); }, qos);
  };
  return r;
}

}  // namespace

const std::vector<RecordableType>& recordable_types() {
  static const std::vector<RecordableType> all = [] {
    std::vector<RecordableType> v;
    AllMessages::for_each([&](auto t) { v.push_back(entry<typename decltype(t)::type>()); });
    return v;
  }();
  return all;
}

const RecordableType* find_recordable(const std::string& name) {
  for (auto& r : recordable_types())
    if (r.ros2_name == name || r.dds_name == name || r.ops->name == name) return &r;
  return nullptr;
}

const std::vector<KnownTopic>& known_topics() {
  static const std::vector<KnownTopic> all = {
      {"lidar/raw", "sensor_msgs/msg/PointCloud2", Qos::sensor()},
      {"imu", "sensor_msgs/msg/Imu", Qos::sensor(200)},
      {"lidar/points", "sensor_msgs/msg/PointCloud2", Qos::sensor()},
      {"odom", "nav_msgs/msg/Odometry", Qos::state()},
      {"odom/fast", "nav_msgs/msg/Odometry", Qos::sensor(20)},
      {"cloud/registered", "sensor_msgs/msg/PointCloud2", Qos::sensor()},
      {"cloud/preview", "sensor_msgs/msg/PointCloud2", Qos::sensor(2)},
      {"map/stats", "peral/msg/MapStats", Qos::state()},
      {"map/octomap", "peral/msg/Octomap", Qos::latched()},
      {"targets", "peral/msg/GroundTargets", Qos::state()},
      {"goal", "geometry_msgs/msg/PoseStamped", Qos::state()},
      {"plan", "nav_msgs/msg/Path", Qos::latched()},
      {"reference", "peral/msg/Reference", Qos::latched()},
      {"planner/status", "peral/msg/PlannerStatus", Qos::state()},
      {"cmd/manual", "geometry_msgs/msg/Twist", Qos::state()},
      {"drive/wheels", "peral/msg/WheelCommand", Qos::state()},
      {"drive/feedback", "peral/msg/WheelCommand", Qos::sensor(20)},
      {"controller/excitation", "peral/msg/ExcitationState", Qos::sensor(20)},
      {"sim/ground_truth", "peral/msg/GroundTruth", Qos::state()},
      {"sim/odom", "nav_msgs/msg/Odometry", Qos::state()},
      {"diagnostics", "peral/msg/Diagnostics", Qos::state(50)},
      {"clock", "peral/msg/Clock", Qos::sensor()},
  };
  return all;
}

const KnownTopic* find_known_topic(const std::string& topic) {
  for (auto& k : known_topics())
    if (k.topic == topic) return &k;
  return nullptr;
}

}  // namespace peral::recording
