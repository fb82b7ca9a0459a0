#include "peral/recording/topic_writer.hpp"

#include "peral/recording/ros2msg.hpp"

namespace peral::recording {

bool TopicWriter::open(const std::string& path, const McapWriterOptions& opt, std::string* error) {
  schemas_.clear(), topics_.clear(), channels_.clear();
  return mcap_.open(path, opt, error);
}

std::uint16_t TopicWriter::channel(const std::string& topic, const RecordableType& type) {
  // ROS 2 tools name DDS topics rt/<name>, but bags and MCAP files store the ROS name /<name>.
  const std::string name = topic.empty() || topic[0] == '/' ? topic : "/" + topic;
  if (auto it = topics_.find(name); it != topics_.end())
    return channels_.at(it->second).type == &type ? it->second : 0;
  auto [schema, fresh] = schemas_.emplace(type.ros2_name, 0);
  if (fresh)
    schema->second = mcap_.add_schema(type.ros2_name, "ros2msg",
                                      builtin_ros2msg_catalog().schema(type.ros2_name));
  if (schema->second == 0) return 0;
  const std::uint16_t id =
      mcap_.add_channel(schema->second, name, "cdr", {{"offered_qos_profiles", ""}});
  if (id == 0) return 0;
  topics_[name] = id;
  channels_[id] = {&type, 0};
  return id;
}

bool TopicWriter::write(std::uint16_t channel, const void* msg, std::uint64_t log_time) {
  auto it = channels_.find(channel);
  if (it == channels_.end() || !it->second.type->to_cdr(msg, buf_)) return false;
  mcap_.write(channel, it->second.sequence++, log_time, log_time, buf_.data(), buf_.size());
  return true;
}

}  // namespace peral::recording
