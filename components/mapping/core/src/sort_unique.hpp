#pragma once
// Sort + unique of 48-bit keys (Morton codes, packed OcTreeKeys) by an LSD radix sort of up to 4
// passes of 12 bits: a fraction of std::sort's cost for the 20k keys of a frame or the millions
// of a reference map. The four digit histograms come from one read of the keys, and a pass whose
// digit is the same for every key (the high bits of a frame's keys, which lie in a few metres)
// is skipped. Larger values fall back to std::sort (same result). `tmp` is scratch.
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace peral::mapping {

inline void sort_unique(std::vector<std::uint64_t>& v, std::vector<std::uint64_t>& tmp) {
  constexpr int kBits = 12, kPasses = 4;
  constexpr std::uint64_t kMask = (1u << kBits) - 1;
  if (v.size() < 2) return;
  if (std::any_of(v.begin(), v.end(), [](std::uint64_t x) { return x >> 48; })) {
    std::sort(v.begin(), v.end());
  } else {
    std::array<std::array<std::uint32_t, std::size_t{1} << kBits>, kPasses> count{};
    for (const auto x : v)
      for (int p = 0; p < kPasses; ++p) ++count[p][(x >> (p * kBits)) & kMask];
    tmp.resize(v.size());
    for (int p = 0; p < kPasses; ++p) {
      const int shift = p * kBits;
      auto& c = count[p];
      if (c[(v[0] >> shift) & kMask] == v.size()) continue;  // one digit for all: order kept
      std::uint32_t sum = 0;
      for (auto& n : c) sum += std::exchange(n, sum);
      for (const auto x : v) tmp[c[(x >> shift) & kMask]++] = x;
      v.swap(tmp);
    }
  }
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace peral::mapping
