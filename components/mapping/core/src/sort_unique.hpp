#pragma once
// Sort + unique of 48-bit keys (Morton codes, packed OcTreeKeys) by an LSD radix sort, 4 passes
// of 12 bits: a fraction of std::sort's cost for the 20k keys of a frame or the millions of a
// reference map. Larger values fall back to std::sort (same result). `tmp` is scratch.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace peral::mapping {

inline void sort_unique(std::vector<std::uint64_t>& v, std::vector<std::uint64_t>& tmp) {
  constexpr int kBits = 12, kBuckets = 1 << kBits;
  if (std::any_of(v.begin(), v.end(), [](std::uint64_t x) { return x >> 48; })) {
    std::sort(v.begin(), v.end());
  } else {
    tmp.resize(v.size());
    std::vector<std::uint32_t> count(kBuckets);
    for (int pass = 0; pass < 4; ++pass) {
      const int shift = pass * kBits;
      std::fill(count.begin(), count.end(), 0u);
      for (auto x : v) ++count[(x >> shift) & (kBuckets - 1)];
      std::uint32_t sum = 0;
      for (auto& c : count) sum += std::exchange(c, sum);
      for (auto x : v) tmp[count[(x >> shift) & (kBuckets - 1)]++] = x;
      v.swap(tmp);
    }
  }
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace peral::mapping
