// append_octree_binary_data writes exactly OcTree::writeBinaryData's bytes.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <random>
#include <sstream>

#include "peral/mapping/octree_binary.hpp"

namespace {

std::vector<std::uint8_t> octomap_bytes(const octomap::OcTree& t) {
  std::ostringstream os;
  t.writeBinaryData(os);
  const std::string s = os.str();
  return {s.begin(), s.end()};
}

std::vector<std::uint8_t> ours(const octomap::OcTree& t) {
  std::vector<std::uint8_t> out{0xAB};  // appends: what was there stays
  peral::mapping::append_octree_binary_data(t, out);
  EXPECT_EQ(out.front(), 0xAB);
  return {out.begin() + 1, out.end()};
}

}  // namespace

TEST(OctreeBinary, SameBytesAsWriteBinaryData) {
  octomap::OcTree empty(0.05);
  EXPECT_EQ(ours(empty), octomap_bytes(empty));
  EXPECT_TRUE(ours(empty).empty());
  for (unsigned seed : {1u, 2u, 3u}) {
    octomap::OcTree t(0.05);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> c(-4.0, 4.0), u(0, 1);
    for (int i = 0; i < 30000; ++i)
      t.updateNode(octomap::point3d(float(c(rng)), float(c(rng)), float(0.25 * c(rng))),
                   u(rng) < 0.7, /*lazy_eval=*/seed == 3);
    // Solid and free blocks that prune into coarser leaves of both kinds.
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        for (int k = 0; k < 16; ++k) {
          t.updateNode(octomap::OcTreeKey(std::uint16_t(33000 + i), std::uint16_t(33000 + j),
                                          std::uint16_t(32768 + k)),
                       true);
          t.updateNode(octomap::OcTreeKey(std::uint16_t(32000 + i), std::uint16_t(33000 + j),
                                          std::uint16_t(32768 + k)),
                       false);
        }
    if (seed == 3) t.updateInnerOccupancy();
    t.prune();
    const auto expect = octomap_bytes(t);
    ASSERT_GT(expect.size(), 1000u);
    EXPECT_EQ(ours(t), expect) << "seed " << seed;
  }
}
