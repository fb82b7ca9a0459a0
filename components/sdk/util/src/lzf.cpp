#include "peral/util/lzf.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace peral::util::lzf {
namespace {

constexpr std::size_t kMaxLiteral = 32, kMaxRef = 264, kWindow = 8192;

void flush_literals(const std::uint8_t* in, std::size_t from, std::size_t to,
                    std::vector<std::uint8_t>& out) {
  while (from < to) {
    const std::size_t len = std::min(kMaxLiteral, to - from);
    out.push_back(static_cast<std::uint8_t>(len - 1));
    out.insert(out.end(), in + from, in + from + len);
    from += len;
  }
}

}  // namespace

bool decompress(const std::uint8_t* in, std::size_t n, std::vector<std::uint8_t>& out) {
  std::size_t ip = 0, op = 0;
  const std::size_t cap = out.size();
  while (ip < n) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run
      const std::size_t len = ctrl + 1;
      if (len > n - ip || len > cap - op) return false;
      std::memcpy(out.data() + op, in + ip, len);
      ip += len, op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= n) return false;
      len += in[ip++];
    }
    if (ip >= n) return false;
    const std::size_t dist = ((static_cast<std::size_t>(ctrl & 31) << 8) | in[ip++]) + 1;
    len += 2;
    if (dist > op || len > cap - op) return false;
    for (std::size_t k = 0; k < len; ++k, ++op)
      out[op] = out[op - dist];  // may overlap: byte by byte
  }
  return op == cap;
}

std::vector<std::uint8_t> compress(const std::uint8_t* in, std::size_t n) {
  std::vector<std::uint8_t> out;
  out.reserve(n + n / kMaxLiteral + 1);
  std::array<std::size_t, 1 << 14> last{};  // position + 1 of the last 3-byte prefix with this hash
  std::size_t i = 0, lit = 0;
  while (i + 2 < n) {
    const std::uint32_t key = static_cast<std::uint32_t>(in[i]) << 16 |
                              static_cast<std::uint32_t>(in[i + 1]) << 8 | in[i + 2];
    const std::size_t h = (key * 2654435761u) >> 18;
    const std::size_t cand = last[h];
    last[h] = i + 1;
    if (cand == 0 || i - (cand - 1) > kWindow || std::memcmp(in + cand - 1, in + i, 3) != 0) {
      ++i;
      continue;
    }
    const std::size_t ref = cand - 1, max_len = std::min(kMaxRef, n - i);
    std::size_t len = 3;
    while (len < max_len && in[ref + len] == in[i + len]) ++len;
    flush_literals(in, lit, i, out);
    const std::size_t off = i - ref - 1, l = len - 2;
    if (l < 7) {
      out.push_back(static_cast<std::uint8_t>(l << 5 | off >> 8));
    } else {
      out.push_back(static_cast<std::uint8_t>(7 << 5 | off >> 8));
      out.push_back(static_cast<std::uint8_t>(l - 7));
    }
    out.push_back(static_cast<std::uint8_t>(off & 0xFF));
    i += len;
    lit = i;
  }
  flush_literals(in, lit, n, out);
  return out;
}

}  // namespace peral::util::lzf
