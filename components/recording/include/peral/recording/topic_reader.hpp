#pragma once
// Typed messages out of an MCAP file (any writer's, `peral record`'s included): each channel's
// schema name resolved to a PERAL type, CDR payloads decoded. Reads front to back like
// McapReader, so a killed recorder's file reads up to its last whole chunk (see status()).
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "peral/message_traits.hpp"
#include "peral/recording/mcap_reader.hpp"
#include "peral/recording/recordable_types.hpp"

namespace peral::recording {

struct TopicMessage {
  std::string topic;                    ///< ROS name without the leading '/': "lidar/raw"
  const RecordableType* type{nullptr};  ///< nullptr: not a PERAL type over CDR
  std::uint64_t log_time{0};            ///< [ns]
  std::shared_ptr<const void> msg;      ///< nullptr when the type is unknown or undecodable

  /// The message as T; nullptr when it is of another type (or undecodable).
  template <class T>
  std::shared_ptr<const T> as() const {
    if (!msg || !type || type->ops != &type_ops<T>()) return nullptr;
    return std::static_pointer_cast<const T>(msg);
  }
};

class TopicReader {
 public:
  bool open(const std::string& path, std::string* error);
  /// Next message in file order, decoded; false at the end (see status()).
  bool next(TopicMessage& out);
  const McapReadStatus& status() const { return mcap_.status(); }
  std::uint64_t undecodable() const { return undecodable_; }

  /// "/lidar/raw" -> "lidar/raw" (MCAP stores ROS names).
  static std::string ros_topic(const McapChannel& channel);
  /// The PERAL type a channel carries; nullptr when its schema is unknown or it is not CDR.
  static const RecordableType* channel_type(const McapReader& reader, const McapChannel& channel);

 private:
  McapReader mcap_;
  McapMessage raw_;
  std::uint64_t undecodable_{0};
};

}  // namespace peral::recording
