#pragma once
// Typed messages into an MCAP file the way `peral record` writes them: one ros2msg schema per
// type (from idl/), one channel per topic named /<topic> (what ROS 2 bags store), CDR payloads
// with their encapsulation header, a sequence number per channel. Used by the recorder
// component and by anything that writes PERAL data as a recording (the odometry tests'
// simulator runs).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "peral/message_traits.hpp"
#include "peral/recording/mcap_writer.hpp"
#include "peral/recording/recordable_types.hpp"

namespace peral::recording {

class TopicWriter {
 public:
  /// Create (truncate) `path`. False with `error` set on failure.
  bool open(const std::string& path, const McapWriterOptions& opt, std::string* error);
  bool is_open() const { return mcap_.is_open(); }
  /// Channel id of `topic` ("odom" or "/odom") carrying `type`, added on first use; 0 when the
  /// file ran out of schema or channel ids, or `topic` already carries another type.
  std::uint16_t channel(const std::string& topic, const RecordableType& type);
  /// Serialise `msg` (of the channel's type) and append it at `log_time` [ns] (also its
  /// publish_time). False when the message does not serialise.
  bool write(std::uint16_t channel, const void* msg, std::uint64_t log_time);
  template <class T>
  bool write(const std::string& topic, const T& msg, std::uint64_t log_time) {
    const RecordableType* type = find_recordable(MessageTraits<T>::name);
    const std::uint16_t id = type ? channel(topic, *type) : 0;
    return id != 0 && write(id, &msg, log_time);
  }
  void flush() { mcap_.flush(); }
  /// Finish the file (summary, footer); idempotent. False on I/O error.
  bool close() { return mcap_.close(); }
  const McapWriterStats& stats() const { return mcap_.stats(); }
  const std::string& error() const { return mcap_.error(); }

 private:
  struct Channel {
    const RecordableType* type;
    std::uint32_t sequence;
  };
  McapWriter mcap_;
  std::map<std::string, std::uint16_t> schemas_;  // ROS 2 type name -> schema id
  std::map<std::string, std::uint16_t> topics_;   // /topic -> channel id
  std::map<std::uint16_t, Channel> channels_;
  std::vector<std::uint8_t> buf_;
};

}  // namespace peral::recording
