#include "peral/mapping/octree_binary.hpp"

#include <octomap/OcTree.h>

namespace peral::mapping {
namespace {

// OccupancyOcTreeBase::writeBinaryNode: per child two bits, bit 2i set for a free leaf, bit
// 2i + 1 for an occupied one, both for a child with children (children 0-3 in the first byte,
// 4-7 in the second); then the children with children, depth first, in order.
void write_node(const octomap::OcTree& t, const octomap::OcTreeNode* node,
                std::vector<std::uint8_t>& out) {
  const octomap::OcTreeNode* kids[8];
  unsigned bits = 0;
  for (unsigned i = 0; i < 8; ++i) {
    kids[i] = nullptr;
    if (!t.nodeChildExists(node, i)) continue;
    const octomap::OcTreeNode* c = t.getNodeChild(node, i);
    if (t.nodeHasChildren(c)) {
      bits |= 3u << (2 * i);
      kids[i] = c;
    } else {
      bits |= (t.isNodeOccupied(c) ? 2u : 1u) << (2 * i);
    }
  }
  out.push_back(static_cast<std::uint8_t>(bits & 0xffu));
  out.push_back(static_cast<std::uint8_t>(bits >> 8));
  for (const auto* c : kids)
    if (c) write_node(t, c, out);
}

}  // namespace

void append_octree_binary_data(const octomap::OcTree& tree, std::vector<std::uint8_t>& out) {
  if (!tree.getRoot()) return;
  // 2 bytes per inner node; a tree has fewer inner nodes than a quarter of its nodes (mostly).
  out.reserve(out.size() + tree.size() / 2 + 16);
  write_node(tree, tree.getRoot(), out);
}

}  // namespace peral::mapping
