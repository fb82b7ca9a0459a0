#pragma once
// Fast DDS side of the bus: one participant per host, a writer per published topic and a
// reader per subscribed topic. Samples written by this same participant are filtered out on
// receipt, so local subscribers get every message exactly once (through the in-process path).
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "peral/host/host_config.hpp"
#include "peral/message_traits.hpp"
#include "peral/qos.hpp"

namespace peral::host {

struct DiscoveredTopic {
  std::string name;      ///< PERAL name (without the ROS 2 "rt/" prefix)
  std::string dds_type;  ///< registered DDS type name
  int writers{0};
  int readers{0};
};

class DdsBridge {
 public:
  using SampleFn = std::function<void(std::shared_ptr<const void>)>;

  DdsBridge(int domain_id, const DdsConfig& cfg, const std::string& participant_name);
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  void add_writer(const std::string& topic, const TypeOps& ops, const Qos& qos);
  void add_reader(const std::string& topic, const TypeOps& ops, const Qos& qos, SampleFn on_sample);
  /// Serialize and send when a remote reader is matched (or always for latched topics, so
  /// late joiners get the last sample).
  void write(const std::string& topic, const void* msg);
  std::size_t remote_readers(const std::string& topic) const;
  std::vector<DiscoveredTopic> discovered() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The settings a bridge really uses: `cfg` with localhost_only forced on when the environment
/// asks for it (PERAL_LOCALHOST_ONLY=1 or ROS 2's ROS_LOCALHOST_ONLY=1; tests set it).
DdsConfig effective_dds_config(const DdsConfig& cfg);

/// DDS wire name of a PERAL topic (ROS 2 convention).
inline std::string dds_topic_name(const std::string& topic) {
  return "rt/" + topic;
}

}  // namespace peral::host
