#include "peral/recording/topic_reader.hpp"

namespace peral::recording {

bool TopicReader::open(const std::string& path, std::string* error) {
  undecodable_ = 0;
  return mcap_.open(path, error);
}

std::string TopicReader::ros_topic(const McapChannel& channel) {
  const std::string& t = channel.topic;
  return t.size() > 1 && t[0] == '/' ? t.substr(1) : t;
}

const RecordableType* TopicReader::channel_type(const McapReader& reader,
                                                const McapChannel& channel) {
  if (channel.message_encoding != "cdr") return nullptr;
  auto s = reader.schemas().find(channel.schema_id);
  return s == reader.schemas().end() ? nullptr : find_recordable(s->second.name);
}

bool TopicReader::next(TopicMessage& out) {
  if (!mcap_.next(raw_)) return false;
  const McapChannel& ch = mcap_.channels().at(raw_.channel_id);
  out.topic = ros_topic(ch);
  out.type = channel_type(mcap_, ch);
  out.log_time = raw_.log_time;
  out.msg = out.type ? out.type->from_cdr(raw_.data.data(), raw_.data.size()) : nullptr;
  if (out.type && !out.msg) ++undecodable_;
  return true;
}

}  // namespace peral::recording
