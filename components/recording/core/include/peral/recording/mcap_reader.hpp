#pragma once
// Reads an MCAP file front to back (the way a stream reader does), so it also reads a file whose
// writer was killed: messages up to the last whole record come out, and the result says the
// file was truncated. Every length field is checked against its enclosing record; a malformed
// file ends the read with an error that names the offset, it never reads out of bounds.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace peral::recording {

struct McapSchema {
  std::uint16_t id{0};
  std::string name, encoding, data;
};
struct McapChannel {
  std::uint16_t id{0}, schema_id{0};
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct McapMessage {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time{0}, publish_time{0};  ///< [ns]
  std::vector<std::uint8_t> data;
};

struct McapReadStatus {
  enum class State { Reading, Complete, Truncated, Error };
  State state{State::Reading};
  std::string error;          ///< set for Error (and what was cut for Truncated)
  std::uint64_t messages{0};  ///< returned so far
  std::uint64_t chunks{0};
  bool footer_ok{false};              ///< summary + footer present and its CRC matched
  std::uint64_t summary_messages{0};  ///< message count from the Statistics record (footer_ok)
};

class McapReader {
 public:
  McapReader() = default;
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  bool open(const std::string& path, std::string* error);
  /// Next message in file order; false at the end (see status()).
  bool next(McapMessage& out);
  const McapReadStatus& status() const { return status_; }
  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::string& profile() const { return profile_; }

 private:
  bool read_record(std::uint8_t& op, std::vector<std::uint8_t>& content);
  bool handle(std::uint8_t op, const std::uint8_t* p, std::size_t n, bool in_chunk);
  bool next_from_chunk(McapMessage& out);
  void finish_summary();
  void fail(const std::string& why);

  std::FILE* file_{nullptr};
  std::uint64_t file_size_{0}, pos_{0};
  std::string path_, profile_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::vector<std::uint8_t> chunk_;  // records of the chunk being read
  std::size_t chunk_pos_{0};
  McapMessage* pending_{nullptr};
  bool got_message_{false};
  McapReadStatus status_;
};

}  // namespace peral::recording
