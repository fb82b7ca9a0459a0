#pragma once
// Morton (Z-order) codes of octree keys, x in the lowest bit of each triple: the order of
// OctoMap's child index (x | y << 1 | z << 2), so ascending codes = the octree's depth-first
// leaf order, and keys that share a code prefix share tree ancestors.
#include <octomap/OcTree.h>  // (OcTreeKey.h alone does not compile)

#include <cstdint>

namespace peral::mapping::morton {

inline std::uint64_t spread(std::uint64_t x) {
  x &= 0xffff;
  x = (x | x << 16) & 0x0000ff0000ffULL;
  x = (x | x << 8) & 0x00f00f00f00fULL;
  x = (x | x << 4) & 0x0c30c30c30c3ULL;
  x = (x | x << 2) & 0x249249249249ULL;
  return x;
}
inline std::uint64_t compact(std::uint64_t x) {
  x &= 0x249249249249ULL;
  x = (x ^ (x >> 2)) & 0x0c30c30c30c3ULL;
  x = (x ^ (x >> 4)) & 0x00f00f00f00fULL;
  x = (x ^ (x >> 8)) & 0x0000ff0000ffULL;
  x = (x ^ (x >> 16)) & 0xffffULL;
  return x;
}
inline std::uint64_t encode(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}
inline std::uint64_t encode(const octomap::OcTreeKey& k) {
  return encode(k[0], k[1], k[2]);
}
inline octomap::OcTreeKey decode(std::uint64_t m) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(compact(m)),
                            static_cast<octomap::key_type>(compact(m >> 1)),
                            static_cast<octomap::key_type>(compact(m >> 2)));
}

}  // namespace peral::mapping::morton
