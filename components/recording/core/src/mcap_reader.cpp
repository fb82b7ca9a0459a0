#include "peral/recording/mcap_reader.hpp"

#include <cerrno>
#include <cstring>

#include "peral/recording/crc32.hpp"
#include "peral/recording/mcap_format.hpp"

namespace peral::recording {

using mcap::Decoder;

namespace {
constexpr std::uint64_t kMaxRecord = 1ull << 32;  // [B] larger records are treated as corrupt
}

McapReader::~McapReader() {
  if (file_) std::fclose(file_);
}

bool McapReader::open(const std::string& path, std::string* error) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) {
    if (error) *error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  std::fseek(file_, 0, SEEK_END);
  file_size_ = static_cast<std::uint64_t>(std::ftell(file_));
  std::fseek(file_, 0, SEEK_SET);
  std::uint8_t magic[8];
  if (std::fread(magic, 1, 8, file_) != 8 || std::memcmp(magic, mcap::kMagic, 8) != 0) {
    if (error) *error = path + ": not an MCAP file (bad magic)";
    return false;
  }
  pos_ = 8;
  std::uint8_t op = 0;
  std::vector<std::uint8_t> c;
  if (!read_record(op, c) || op != mcap::kHeader) {
    if (error) *error = path + ": missing MCAP header record";
    return false;
  }
  Decoder d(c.data(), c.size());
  profile_ = d.str();
  return true;
}

void McapReader::fail(const std::string& why) {
  status_.state = McapReadStatus::State::Error;
  status_.error = path_ + ": " + why;
}

bool McapReader::read_record(std::uint8_t& op, std::vector<std::uint8_t>& content) {
  std::uint8_t head[9];
  std::size_t got = std::fread(head, 1, 9, file_);
  if (got == 0) {
    status_.state = McapReadStatus::State::Truncated;
    status_.error = "file ends before the data end record (writer did not close it)";
    return false;
  }
  if (got < 9) {
    status_.state = McapReadStatus::State::Truncated;
    status_.error = "record header cut at offset " + std::to_string(pos_);
    return false;
  }
  op = head[0];
  std::uint64_t len = 0;
  for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(head[1 + i]) << (8 * i);
  if (len > kMaxRecord || len > file_size_ - pos_ - 9) {
    status_.state = McapReadStatus::State::Truncated;
    status_.error = "record at offset " + std::to_string(pos_) + " (op " + std::to_string(op) +
                    ", " + std::to_string(len) + " B) runs past the end of the file";
    return false;
  }
  content.resize(static_cast<std::size_t>(len));
  if (len && std::fread(content.data(), 1, content.size(), file_) != content.size()) {
    status_.state = McapReadStatus::State::Truncated;
    status_.error = "short read at offset " + std::to_string(pos_);
    return false;
  }
  pos_ += 9 + len;
  return true;
}

// One record of the data section or of a chunk. Messages land in *pending_.
bool McapReader::handle(std::uint8_t op, const std::uint8_t* p, std::size_t n, bool in_chunk) {
  Decoder d(p, n);
  switch (op) {
    case mcap::kSchema: {
      McapSchema s;
      s.id = d.u16();
      s.name = d.str();
      s.encoding = d.str();
      s.data = d.str();
      if (!d.ok()) return fail("malformed schema record"), false;
      if (s.id != 0) schemas_[s.id] = std::move(s);
      return true;
    }
    case mcap::kChannel: {
      McapChannel c;
      c.id = d.u16();
      c.schema_id = d.u16();
      c.topic = d.str();
      c.message_encoding = d.str();
      c.metadata = d.str_map();
      if (!d.ok()) return fail("malformed channel record"), false;
      channels_[c.id] = std::move(c);
      return true;
    }
    case mcap::kMessage: {
      McapMessage& m = *pending_;
      m.channel_id = d.u16();
      m.sequence = d.u32();
      m.log_time = d.u64();
      m.publish_time = d.u64();
      if (!d.ok()) return fail("malformed message record"), false;
      if (!channels_.count(m.channel_id))
        return fail("message on unknown channel " + std::to_string(m.channel_id)), false;
      const std::uint8_t* body = d.span(d.remaining());
      m.data.assign(body, body + (n - 22));
      got_message_ = true;
      return true;
    }
    case mcap::kChunk: {
      if (in_chunk) return fail("chunk inside a chunk"), false;
      d.u64();  // start time
      d.u64();  // end time
      std::uint64_t usize = d.u64();
      std::uint32_t crc = d.u32();
      std::string compression = d.str();
      std::uint64_t rsize = d.u64();
      const std::uint8_t* records = d.span(rsize);
      if (!d.ok() || !records) return fail("malformed chunk record"), false;
      if (!compression.empty())
        return fail("unsupported chunk compression '" + compression + "'"), false;
      if (usize != rsize) return fail("chunk sizes disagree"), false;
      if (crc != 0 && crc32(records, rsize) != crc) return fail("chunk CRC mismatch"), false;
      chunk_.assign(records, records + rsize);
      chunk_pos_ = 0;
      ++status_.chunks;
      return true;
    }
    case mcap::kDataEnd:
      finish_summary();
      return false;
    default:
      return true;  // indexes, attachments, metadata, unknown: skipped
  }
}

bool McapReader::next_from_chunk(McapMessage& out) {
  while (chunk_pos_ < chunk_.size()) {
    Decoder d(chunk_.data() + chunk_pos_, chunk_.size() - chunk_pos_);
    std::uint8_t op = d.u8();
    std::uint64_t len = d.u64();
    const std::uint8_t* body = d.span(len);
    if (!d.ok() || !body) {
      fail("record inside a chunk runs past the chunk");
      chunk_.clear();
      return false;
    }
    chunk_pos_ += 9 + static_cast<std::size_t>(len);
    pending_ = &out;
    got_message_ = false;
    if (!handle(op, body, static_cast<std::size_t>(len), true)) {
      chunk_.clear();
      return false;
    }
    if (got_message_) return true;
  }
  chunk_.clear();
  chunk_pos_ = 0;
  return false;
}

bool McapReader::next(McapMessage& out) {
  std::vector<std::uint8_t> content;
  while (status_.state == McapReadStatus::State::Reading) {
    if (!chunk_.empty()) {
      if (next_from_chunk(out)) {
        ++status_.messages;
        return true;
      }
      continue;
    }
    std::uint8_t op = 0;
    if (!read_record(op, content)) break;
    pending_ = &out;
    got_message_ = false;
    if (!handle(op, content.data(), content.size(), false)) break;
    if (got_message_) {
      ++status_.messages;
      return true;
    }
  }
  return false;
}

// After Data End: the summary, the summary offsets and the footer. Checks the footer CRC and
// takes the message count from Statistics; any problem leaves footer_ok false.
void McapReader::finish_summary() {
  status_.state = McapReadStatus::State::Complete;
  const std::uint64_t summary_start = pos_;
  if (file_size_ < summary_start + 8 + 29) return;
  std::vector<std::uint8_t> rest(static_cast<std::size_t>(file_size_ - summary_start));
  if (std::fread(rest.data(), 1, rest.size(), file_) != rest.size()) return;
  const std::size_t footer_at = rest.size() - 8 - 29;
  if (std::memcmp(rest.data() + rest.size() - 8, mcap::kMagic, 8) != 0 ||
      rest[footer_at] != mcap::kFooter)
    return;
  Decoder f(rest.data() + footer_at + 9, 20);
  std::uint64_t s_start = f.u64();
  f.u64();
  std::uint32_t crc = f.u32();
  if (s_start != 0 && s_start != summary_start) return;
  if (crc != 0 && crc32(rest.data(), footer_at + 9 + 16) != crc) return;
  Decoder d(rest.data(), footer_at);
  while (d.ok() && d.remaining() > 0) {
    std::uint8_t op = d.u8();
    std::uint64_t len = d.u64();
    const std::uint8_t* body = d.span(len);
    if (!body) return;
    if (op == mcap::kStatistics)
      status_.summary_messages = Decoder(body, static_cast<std::size_t>(len)).u64();
  }
  status_.footer_ok = d.ok();
}

}  // namespace peral::recording
