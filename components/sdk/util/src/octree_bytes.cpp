#include "peral/util/octree_bytes.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

namespace peral::util {
namespace {

constexpr int kTreeDepth = 16;  // OctoMap's OcTree: keys of 16 bits, leaves at depth 16

struct Walk {
  Walk(const std::uint8_t* data, std::size_t size) : d(data), n(size) {}
  const std::uint8_t* d;
  std::size_t n, pos{0}, nodes{1};  // the root exists before its children are read
  std::string why;

  // Binary data: the node at `depth` has been created; read its children. Recursion <= 16 deep.
  bool binary_node(int depth) {
    if (n - pos < 2) return fail("truncated at byte " + std::to_string(pos));
    const std::uint16_t bits = static_cast<std::uint16_t>(d[pos] | d[pos + 1] << 8);
    pos += 2;
    int n_inner = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned code =
          (bits >> (2 * i)) & 3u;  // bit 2i: free, bit 2i+1: occupied; both: inner
      if (code == 0) continue;
      ++nodes;
      n_inner += code == 3;
    }
    if (n_inner > 0 && depth + 1 >= kTreeDepth)
      return fail("inner node below depth " + std::to_string(kTreeDepth) + " at byte " +
                  std::to_string(pos - 2));
    for (int k = 0; k < n_inner; ++k)
      if (!binary_node(depth + 1)) return false;
    return true;
  }

  // Full data: float log-odds, then a child mask byte; children follow in order.
  bool full_node(int depth) {
    if (n - pos < 5) return fail("truncated at byte " + std::to_string(pos));
    float v;
    std::memcpy(&v, d + pos, 4);
    if (!std::isfinite(v)) return fail("non-finite node value at byte " + std::to_string(pos));
    const std::uint8_t mask = d[pos + 4];
    pos += 5;
    if (mask && depth >= kTreeDepth)
      return fail("node below depth " + std::to_string(kTreeDepth) + " at byte " +
                  std::to_string(pos - 5));
    for (int i = 0; i < 8; ++i) {
      if (!(mask >> i & 1)) continue;
      ++nodes;
      if (!full_node(depth + 1)) return false;
    }
    return true;
  }

  bool fail(std::string w) {
    why = std::move(w);
    return false;
  }
};

OctreeBytesCheck finish(const Walk& w, bool ok) {
  OctreeBytesCheck r;
  r.ok = ok;
  r.why = w.why;
  r.nodes = w.nodes;
  r.consumed = w.pos;
  return r;
}

OctreeBytesCheck fail(std::string why) {
  OctreeBytesCheck r;
  r.why = std::move(why);
  return r;
}

// Whitespace-separated tokens as `istream >> token` sees them, plus "skip to end of line".
struct Tokens {
  const char* d;
  std::size_t n, pos{0};
  std::string_view next() {
    while (pos < n && std::isspace(static_cast<unsigned char>(d[pos]))) ++pos;
    const std::size_t b = pos;
    while (pos < n && !std::isspace(static_cast<unsigned char>(d[pos]))) ++pos;
    return {d + b, pos - b};
  }
  void skip_line() {
    while (pos < n && d[pos] != '\n') ++pos;
    if (pos < n) ++pos;
  }
};

}  // namespace

bool octree_resolution_ok(double r) {
  return std::isfinite(r) && r >= 1e-4 && r <= 1e3;
}

OctreeBytesCheck check_octree_binary_data(const std::uint8_t* data, std::size_t n) {
  Walk w(data, data ? n : 0);
  const bool ok = w.binary_node(0);
  return finish(w, ok);
}

OctreeBytesCheck check_octree_file(const std::uint8_t* data, std::size_t n) {
  if (!data) n = 0;
  const std::string_view text(reinterpret_cast<const char*>(data), n);
  static constexpr std::string_view kBinary = "# Octomap OcTree binary file",
                                    kFull = "# Octomap OcTree file";
  const bool binary = text.substr(0, kBinary.size()) == kBinary;
  if (!binary && text.substr(0, kFull.size()) != kFull)
    return fail("missing '# Octomap OcTree' first line");
  Tokens t{text.data(), n};
  t.skip_line();
  std::string id;
  double res = 0;
  std::uint64_t size = 0;
  bool have_size = false, have_res = false, have_data = false;
  while (!have_data && t.pos < n) {
    const std::string_view tok = t.next();
    if (tok.empty()) break;
    if (tok == "data") {
      t.skip_line();
      have_data = true;
    } else if (tok[0] == '#') {
      t.skip_line();
    } else if (tok == "id") {
      id = std::string(t.next());
    } else if (tok == "res" || tok == "size") {
      const std::string_view v = t.next();
      const auto r = tok == "res" ? std::from_chars(v.data(), v.data() + v.size(), res)
                                  : std::from_chars(v.data(), v.data() + v.size(), size);
      if (r.ec != std::errc() || r.ptr != v.data() + v.size() || v.empty())
        return fail("header " + std::string(tok) + " '" + std::string(v) + "' is not a number");
      (tok == "res" ? have_res : have_size) = true;
    } else {
      return fail("unknown header keyword '" + std::string(tok) + "'");
    }
  }
  if (!have_data) return fail("header has no 'data' line");
  if (id != "OcTree") return fail("tree id '" + id + "' is not OcTree");
  if (!have_size || !have_res) return fail("header lacks size or res");
  if (!octree_resolution_ok(res))
    return fail("resolution " + std::to_string(res) + " outside [1e-4, 1e3] m");
  const std::uint8_t* body = data + t.pos;
  const std::size_t left = n - t.pos;
  OctreeBytesCheck r;
  if (size == 0) {
    r.ok = true;
  } else {
    Walk w(body, left);
    const bool ok = binary ? w.binary_node(0) : w.full_node(0);
    r = finish(w, ok);
    if (r.ok && r.nodes != size) {
      r.ok = false;
      r.why = "header size " + std::to_string(size) + " but the data holds " +
              std::to_string(r.nodes) + " nodes";
    }
  }
  r.consumed += t.pos;
  r.resolution = res;
  return r;
}

}  // namespace peral::util
