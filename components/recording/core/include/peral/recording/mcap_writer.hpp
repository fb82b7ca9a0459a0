#pragma once
// Writes an MCAP file (profile ros2 by default): schemas and channels in the data section as
// they are added, messages in uncompressed chunks, each chunk followed by its message indexes
// and flushed to the OS as soon as it closes, so a killed recorder leaves a file that stream
// readers read up to the last whole chunk. close() adds the summary (schemas, channels, chunk
// indexes, statistics), summary offsets and footer, which indexed readers need.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace peral::recording {

struct McapWriterOptions {
  std::size_t chunk_size{1 << 20};  ///< [B] a chunk closes when its records reach this size
  std::string profile{"ros2"};      ///< Header.profile
  std::string library{"peral"};     ///< Header.library
};

struct McapWriterStats {
  std::uint64_t messages{0};
  std::uint64_t chunks{0};
  std::uint64_t bytes_written{0};  ///< [B] file size so far (closed chunks and records)
  std::uint64_t message_bytes{0};  ///< [B] sum of message payloads
  std::uint64_t start_time{0};     ///< [ns] earliest log_time
  std::uint64_t end_time{0};       ///< [ns] latest log_time
};

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Create (truncate) `path` and write magic + header. False with `error` set on failure.
  bool open(const std::string& path, const McapWriterOptions& opt, std::string* error);
  bool is_open() const { return file_ != nullptr; }
  /// Returns the new schema id (1..65535), 0 on overflow.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  /// Returns the new channel id (ids start at 1), 0 on overflow.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Append a message (log_time, publish_time in ns). Messages must come in log_time order
  /// per channel for a well-ordered index; the writer does not reorder.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);
  /// Close the open chunk (if any) and hand everything to the OS.
  void flush();
  /// Finish the file: last chunk, data end, summary, footer. Idempotent. False on I/O error.
  bool close();
  const McapWriterStats& stats() const { return stats_; }
  /// Tests: drop the file handle without finishing the file, as a killed process would.
  void abandon_for_test();
  const std::string& error() const { return error_; }

 private:
  struct IndexEntry {
    std::uint64_t log_time, offset;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, records_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void put(const std::vector<std::uint8_t>& bytes);
  void put_record(std::uint8_t op, const std::vector<std::uint8_t>& content);
  void close_chunk();

  std::FILE* file_{nullptr};
  McapWriterOptions opt_;
  std::string error_;
  std::uint64_t pos_{0};
  std::vector<std::vector<std::uint8_t>> schema_records_,
      channel_records_;              // contents, for the summary
  std::vector<std::uint8_t> chunk_;  // open chunk's records
  std::uint64_t chunk_start_{0}, chunk_end_{0};
  std::map<std::uint16_t, std::vector<IndexEntry>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  McapWriterStats stats_;
  bool summary_started_{false};
  std::uint32_t summary_crc_{0};
};

}  // namespace peral::recording
