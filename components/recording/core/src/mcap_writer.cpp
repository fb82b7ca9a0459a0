#include "peral/recording/mcap_writer.hpp"

#include <cerrno>
#include <cstring>

#include "peral/recording/crc32.hpp"
#include "peral/recording/mcap_format.hpp"

namespace peral::recording {

using mcap::Encoder;

McapWriter::~McapWriter() {
  close();
}

bool McapWriter::open(const std::string& path, const McapWriterOptions& opt, std::string* error) {
  close();
  opt_ = opt;
  error_.clear();
  pos_ = 0;
  schema_records_.clear();
  channel_records_.clear();
  chunk_.clear();
  chunk_index_.clear();
  chunks_.clear();
  channel_counts_.clear();
  stats_ = {};
  summary_started_ = false;
  summary_crc_ = 0;
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    error_ = "cannot create " + path + ": " + std::strerror(errno);
    if (error) *error = error_;
    return false;
  }
  put(std::vector<std::uint8_t>(mcap::kMagic, mcap::kMagic + 8));
  std::vector<std::uint8_t> h;
  Encoder e(h);
  e.str(opt_.profile);
  e.str(opt_.library);
  put_record(mcap::kHeader, h);
  return true;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  if (!file_ || schema_records_.size() >= 0xFFFE) return 0;
  auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::vector<std::uint8_t> c;
  Encoder e(c);
  e.u16(id);
  e.str(name);
  e.str(encoding);
  e.str(data);  // uint32 length-prefixed bytes: same layout as a string
  put_record(mcap::kSchema, c);
  schema_records_.push_back(std::move(c));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (!file_ || channel_records_.size() >= 0xFFFE) return 0;
  auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::vector<std::uint8_t> c;
  Encoder e(c);
  e.u16(id);
  e.u16(schema_id);
  e.str(topic);
  e.str(encoding);
  e.str_map(metadata);
  put_record(mcap::kChannel, c);
  channel_records_.push_back(std::move(c));
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (!file_) return;
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_index_[channel].push_back({log_time, chunk_.size()});
  Encoder e(chunk_);
  e.u8(mcap::kMessage);
  e.u64(2 + 4 + 8 + 8 + size);
  e.u16(channel);
  e.u32(sequence);
  e.u64(log_time);
  e.u64(publish_time);
  e.bytes(data, size);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  if (stats_.messages == 0 || log_time < stats_.start_time) stats_.start_time = log_time;
  stats_.end_time = std::max(stats_.end_time, log_time);
  ++stats_.messages;
  stats_.message_bytes += size;
  ++channel_counts_[channel];
  if (chunk_.size() >= opt_.chunk_size) close_chunk();
}

void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci{chunk_start_, chunk_end_, pos_, 0, 0, chunk_.size(), {}};
  std::vector<std::uint8_t> c;
  c.reserve(chunk_.size() + 64);
  Encoder e(c);
  e.u64(chunk_start_);
  e.u64(chunk_end_);
  e.u64(chunk_.size());                        // uncompressed_size
  e.u32(crc32(chunk_.data(), chunk_.size()));  // uncompressed_crc
  e.str("");                                   // no compression
  e.u64(chunk_.size());
  e.bytes(chunk_.data(), chunk_.size());
  put_record(mcap::kChunk, c);
  ci.length = pos_ - ci.offset;
  // One message index per channel in this chunk, right after it.
  std::uint64_t index_start = pos_;
  for (auto& [channel, entries] : chunk_index_) {
    ci.index_offsets[channel] = pos_;
    std::vector<std::uint8_t> m;
    Encoder me(m);
    me.u16(channel);
    me.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (auto& x : entries) {
      me.u64(x.log_time);
      me.u64(x.offset);
    }
    put_record(mcap::kMessageIndex, m);
  }
  ci.index_length = pos_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  ++stats_.chunks;
  if (file_) std::fflush(file_);
}

void McapWriter::flush() {
  close_chunk();
  if (file_) std::fflush(file_);
}

bool McapWriter::close() {
  if (!file_) return error_.empty();
  close_chunk();
  std::vector<std::uint8_t> de;
  Encoder(de).u32(0);  // data section CRC not computed
  put_record(mcap::kDataEnd, de);
  summary_started_ = true;  // from here on put() folds every byte into the footer's CRC
  summary_crc_ = 0;

  // Summary: groups by opcode, each recorded in a summary offset.
  const std::uint64_t summary_start = pos_;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& contents) {
    if (contents.empty()) return;
    std::uint64_t start = pos_;
    for (auto& c : contents) put_record(op, c);
    groups.push_back({op, start, pos_ - start});
  };
  group(mcap::kSchema, schema_records_);
  group(mcap::kChannel, channel_records_);
  std::vector<std::vector<std::uint8_t>> chunk_indexes;
  for (auto& ci : chunks_) {
    std::vector<std::uint8_t> c;
    Encoder e(c);
    e.u64(ci.start_time);
    e.u64(ci.end_time);
    e.u64(ci.offset);
    e.u64(ci.length);
    std::size_t at = e.begin_len32();
    for (auto& [ch, off] : ci.index_offsets) {
      e.u16(ch);
      e.u64(off);
    }
    e.end_len32(at);
    e.u64(ci.index_length);
    e.str("");
    e.u64(ci.records_size);  // compressed size == uncompressed (no compression)
    e.u64(ci.records_size);
    chunk_indexes.push_back(std::move(c));
  }
  group(mcap::kChunkIndex, chunk_indexes);
  std::vector<std::uint8_t> st;
  {
    Encoder e(st);
    e.u64(stats_.messages);
    e.u16(static_cast<std::uint16_t>(schema_records_.size()));
    e.u32(static_cast<std::uint32_t>(channel_records_.size()));
    e.u32(0);  // attachments
    e.u32(0);  // metadata
    e.u32(static_cast<std::uint32_t>(chunks_.size()));
    e.u64(stats_.messages ? stats_.start_time : 0);
    e.u64(stats_.messages ? stats_.end_time : 0);
    std::size_t at = e.begin_len32();
    for (auto& [ch, n] : channel_counts_) {
      e.u16(ch);
      e.u64(n);
    }
    e.end_len32(at);
  }
  group(mcap::kStatistics, {st});
  const std::uint64_t offsets_start = pos_;
  for (auto& g : groups) {
    std::vector<std::uint8_t> c;
    Encoder e(c);
    e.u8(g.op);
    e.u64(g.start);
    e.u64(g.length);
    put_record(mcap::kSummaryOffset, c);
  }
  // Footer: the CRC covers the summary and summary offset sections and the footer up to its CRC.
  std::vector<std::uint8_t> footer;
  {
    Encoder e(footer);
    e.u8(mcap::kFooter);
    e.u64(8 + 8 + 4);
    e.u64(summary_start);
    e.u64(offsets_start);
  }
  std::uint32_t crc = crc32_update(summary_crc_, footer.data(), footer.size());
  Encoder(footer).u32(crc);
  put(footer);
  put(std::vector<std::uint8_t>(mcap::kMagic, mcap::kMagic + 8));
  bool ok = std::fflush(file_) == 0 && error_.empty();
  if (std::fclose(file_) != 0) ok = false;
  file_ = nullptr;
  if (!ok && error_.empty()) error_ = "I/O error while closing the MCAP file";
  return ok;
}

void McapWriter::abandon_for_test() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

void McapWriter::put(const std::vector<std::uint8_t>& bytes) {
  if (!file_) return;
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() &&
      error_.empty())
    error_ = std::string("write failed: ") + std::strerror(errno);
  if (summary_started_) summary_crc_ = crc32_update(summary_crc_, bytes.data(), bytes.size());
  pos_ += bytes.size();
  stats_.bytes_written = pos_;
}

void McapWriter::put_record(std::uint8_t op, const std::vector<std::uint8_t>& content) {
  std::vector<std::uint8_t> head;
  Encoder e(head);
  e.u8(op);
  e.u64(content.size());
  put(head);
  put(content);
}

}  // namespace peral::recording
