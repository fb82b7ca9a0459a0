// libFuzzer: LZF. Arbitrary bytes decompress (or fail) inside the output buffer, and compressing
// then decompressing any input gives it back.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "peral/util/lzf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(data[0]) << 4 |
                                data[1]);  // claimed raw size
  (void)peral::util::lzf::decompress(data + 2, size - 2, out);
  const auto packed = peral::util::lzf::compress(data, size);
  std::vector<std::uint8_t> back(size);
  if (!peral::util::lzf::decompress(packed.data(), packed.size(), back) ||
      std::memcmp(back.data(), data, size) != 0)
    std::abort();
  return 0;
}
