#pragma once
// MCAP record opcodes and little-endian field encoding, from the published MCAP specification
// (format version 0: magic 0x89 "MCAP0\r\n"; records = opcode u8, content length u64, content).
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace peral::recording::mcap {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Appends fields to a byte buffer (all integers little-endian).
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void bytes(const void* p, std::size_t n) {
    if (n == 0) return;
    std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void str_map(const std::map<std::string, std::string>& m) {
    std::size_t at = begin_len32();
    for (auto& [k, v] : m) {
      str(k);
      str(v);
    }
    end_len32(at);
  }
  /// Reserve a u32 byte-length prefix; end_len32 fills it with the bytes written since.
  std::size_t begin_len32() {
    u32(0);
    return out_.size();
  }
  void end_len32(std::size_t at) {
    auto n = static_cast<std::uint32_t>(out_.size() - at);
    std::memcpy(out_.data() + at - 4, &n, 4);  // little-endian host (x86_64, aarch64)
  }
  std::size_t size() const { return out_.size(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

/// Reads fields from a bounded byte range; every read checks the bound (ok() turns false and
/// stays false), so a malformed record can never read outside its own content.
class Decoder {
 public:
  Decoder(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    std::uint32_t n = u32();
    if (!take(n)) return {};
    return std::string(reinterpret_cast<const char*>(p_ + pos_ - n), n);
  }
  /// A sub-range of `n` bytes (nullptr when out of bounds).
  const std::uint8_t* span(std::uint64_t n) {
    if (!take(n)) return nullptr;
    return p_ + pos_ - n;
  }
  std::map<std::string, std::string> str_map() {
    std::map<std::string, std::string> m;
    std::uint32_t n = u32();
    const std::uint8_t* s = span(n);
    if (!s) return m;
    Decoder d(s, n);
    while (d.ok() && d.remaining() > 0) {
      auto k = d.str();
      auto v = d.str();
      if (d.ok()) m[k] = v;
    }
    if (!d.ok()) ok_ = false;
    return m;
  }
  bool ok() const { return ok_; }
  std::size_t remaining() const { return n_ - pos_; }
  std::size_t pos() const { return pos_; }

 private:
  bool take(std::uint64_t n) {
    if (!ok_ || n > n_ - pos_) {
      ok_ = false;
      return false;
    }
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  std::uint64_t le(int n) {
    if (!take(static_cast<std::uint64_t>(n))) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[pos_ - n + i]) << (8 * i);
    return v;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_{0};
  bool ok_{true};
};

}  // namespace peral::recording::mcap
