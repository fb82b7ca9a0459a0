#pragma once
// LZF (liblzf's byte format, as used by PCD `DATA binary_compressed`), written from the format:
//   ctrl < 32      : a literal run of ctrl + 1 bytes follows
//   ctrl >> 5 in 1..6 : back-reference of (ctrl >> 5) + 2 bytes, distance ((ctrl & 31) << 8 | next)
//   + 1 ctrl >> 5 == 7 : as above with length 7 + next byte + 2 (up to 264 bytes from 3 input
//   bytes)
// The decoder is total: a reference before the start, past either end, or output of any other
// size than expected is a failure, never a read or write outside the buffers.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace peral::util::lzf {

/// Largest output / input ratio a valid stream can have (264 bytes from a 3-byte reference).
inline constexpr std::size_t kMaxExpansion = 88;

/// Decompress `n` bytes into exactly `out.size()` bytes. False when the stream is malformed or
/// does not produce exactly that many bytes.
bool decompress(const std::uint8_t* in, std::size_t n, std::vector<std::uint8_t>& out);
/// Greedy compressor (hash of 3-byte prefixes, 8 KiB window). Always succeeds.
std::vector<std::uint8_t> compress(const std::uint8_t* in, std::size_t n);

}  // namespace peral::util::lzf
