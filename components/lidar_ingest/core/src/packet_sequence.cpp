#include "peral/lidar_ingest/packet_sequence.hpp"

namespace peral::lidar_ingest {

PacketSequence::Kind PacketSequence::add(std::uint16_t seq) {
  const auto slot = [](std::uint32_t s) { return static_cast<std::size_t>(s % kWindow); };
  if (!last_) {
    seen_.set();  // nothing before the first number was counted lost, so nothing can be "found"
    last_ = seq;
    return Kind::First;
  }
  const int d =
      static_cast<std::int16_t>(static_cast<std::uint16_t>(seq - *last_));  // +1: next in order
  if (d > 0) {
    if (d > kWindow) {
      seen_.reset();
    } else {
      for (int k = 1; k < d; ++k) seen_[slot(*last_ + static_cast<std::uint32_t>(k))] = false;
    }
    st_.lost += static_cast<std::uint64_t>(d - 1);
    seen_[slot(seq)] = true;
    last_ = seq;
    return d == 1 ? Kind::InOrder : Kind::Gap;
  }
  if (d == 0) {
    ++st_.duplicates;
    return Kind::Duplicate;
  }
  if (-d < kWindow) {
    if (seen_[slot(seq)]) {
      ++st_.duplicates;
      return Kind::Duplicate;
    }
    seen_[slot(seq)] = true;  // counted lost when skipped: take it back
    --st_.lost;
    ++st_.reordered;
    return Kind::Late;
  }
  ++st_.restarts;
  seen_.set();
  last_ = seq;
  return Kind::Restart;
}

}  // namespace peral::lidar_ingest
