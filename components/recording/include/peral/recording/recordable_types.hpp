#pragma once
// Every PERAL topic type as the recorder and player need it: ROS 2 name (MCAP schema name),
// DDS name, CDR (de)serialization with the 4-byte encapsulation header (what ROS 2 bags store),
// and typed publish/subscribe through a Context without knowing the type at compile time.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peral/context.hpp"

namespace peral::recording {

using ErasedPublish = std::function<void(std::shared_ptr<const void>)>;

struct RecordableType {
  const TypeOps* ops{nullptr};
  std::string ros2_name;  ///< sensor_msgs/msg/PointCloud2 (MCAP schema name)
  std::string dds_name;   ///< sensor_msgs::msg::dds_::PointCloud2_
  std::function<bool(const void* msg, std::vector<std::uint8_t>& cdr)> to_cdr;
  /// nullptr when the bytes do not decode as this type.
  std::function<std::shared_ptr<const void>(const std::uint8_t* cdr, std::size_t size)> from_cdr;
  std::function<ErasedPublish(Context& ctx, const std::string& topic, const Qos& qos)> advertise;
  std::function<void(Context& ctx, const std::string& topic, const Qos& qos,
                     detail::ErasedCallback cb)>
      subscribe;
};

const std::vector<RecordableType>& recordable_types();
/// By ROS 2, DDS or C++ name; nullptr when unknown.
const RecordableType* find_recordable(const std::string& name);

/// PERAL's standard topics (the README table): type and QoS, so they can be recorded by name.
struct KnownTopic {
  std::string topic;
  std::string ros2_type;
  Qos qos;
};
const std::vector<KnownTopic>& known_topics();
const KnownTopic* find_known_topic(const std::string& topic);

}  // namespace peral::recording
