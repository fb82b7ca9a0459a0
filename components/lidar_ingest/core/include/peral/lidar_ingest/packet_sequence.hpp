#pragma once
// Counts lost, reordered and duplicate packets from a 16-bit wrapping sequence number (Livox
// udp_cnt). Differences are taken modulo 2^16 as signed, so 65535 -> 0 is the next packet and a
// swapped pair is one late packet, not 65,535 lost. A gap is counted lost at once and taken back
// when the missing packet arrives within the last kWindow numbers; a packet further behind means
// the sender restarted its counter.
#include <bitset>
#include <cstdint>
#include <optional>

namespace peral::lidar_ingest {

struct SequenceStats {
  std::uint64_t lost{0}, reordered{0}, duplicates{0}, restarts{0};
};

class PacketSequence {
 public:
  static constexpr int kWindow = 1024;
  enum class Kind { First, InOrder, Gap, Late, Duplicate, Restart };
  Kind add(std::uint16_t seq);
  /// A new sender took the stream over: its counter is unrelated to the last one (a restart).
  void restart() {
    ++st_.restarts;
    last_.reset();
  }
  const SequenceStats& stats() const { return st_; }

 private:
  std::optional<std::uint16_t> last_;  ///< highest number seen (modulo 2^16)
  std::bitset<kWindow> seen_;  ///< received flags of the last kWindow numbers, by seq % kWindow
  SequenceStats st_;
};

}  // namespace peral::lidar_ingest
