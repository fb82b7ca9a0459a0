// libFuzzer: the drive board's serial stream, fed in chunks whose sizes the input chooses. Every
// frame decoded must re-encode to bytes that occur in the input, speeds must be finite, and the
// decoder must find the same frames however the stream is chunked.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "peral/controller/serial_protocol.hpp"

using namespace peral::controller;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t chunk = 1 + data[0] % 32;
  const std::uint8_t* s = data + 1;
  const std::size_t n = size - 1;
  FrameDecoder whole, parts;
  const auto a = whole.feed(s, n);
  std::vector<WheelFrame> b;
  for (std::size_t i = 0; i < n; i += chunk)
    for (const auto& f : parts.feed(s + i, std::min(chunk, n - i))) b.push_back(f);
  if (a.size() != b.size()) std::abort();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].seq != b[i].seq || !std::isfinite(a[i].left) || !std::isfinite(a[i].right))
      std::abort();
    const auto bytes = encode(a[i]);
    if (std::search(s, s + n, bytes.begin(), bytes.end()) == s + n) std::abort();
  }
  return 0;
}
