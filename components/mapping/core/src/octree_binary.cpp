#include "peral/mapping/octree_binary.hpp"

#include <octomap/OcTree.h>

namespace peral::mapping {

// OccupancyOcTreeBase::writeBinaryNode: per child two bits, bit 2i set for a free leaf, bit
// 2i + 1 for an occupied one, both for a child with children (children 0-3 in the first byte,
// 4-7 in the second); then the children with children, depth first, in order.
unsigned octree_binary_record(const octomap::OcTree& t, const octomap::OcTreeNode* node) {
  unsigned bits = 0;
  for (unsigned i = 0; i < 8; ++i) {
    if (!t.nodeChildExists(node, i)) continue;
    const octomap::OcTreeNode* c = t.getNodeChild(node, i);
    bits |= (t.nodeHasChildren(c) ? 3u : t.isNodeOccupied(c) ? 2u : 1u) << (2 * i);
  }
  return bits;
}

void append_octree_binary_node(const octomap::OcTree& t, const octomap::OcTreeNode* node,
                               std::vector<std::uint8_t>& out) {
  const unsigned bits = octree_binary_record(t, node);
  out.push_back(static_cast<std::uint8_t>(bits & 0xffu));
  out.push_back(static_cast<std::uint8_t>(bits >> 8));
  for (unsigned i = 0; i < 8; ++i)
    if (((bits >> (2 * i)) & 3u) == 3u) append_octree_binary_node(t, t.getNodeChild(node, i), out);
}

void append_octree_binary_data(const octomap::OcTree& tree, std::vector<std::uint8_t>& out) {
  if (!tree.getRoot()) return;
  // 2 bytes per inner node; a tree has fewer inner nodes than a quarter of its nodes (mostly).
  out.reserve(out.size() + tree.size() / 2 + 16);
  append_octree_binary_node(tree, tree.getRoot(), out);
}

}  // namespace peral::mapping
