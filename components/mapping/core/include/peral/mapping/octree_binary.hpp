#pragma once
// OcTree::writeBinaryData's bytes (the map/octomap message), written straight into a byte vector.
// Why: OctoMap writes two single bytes per inner node through std::ostream (a virtual call and
// a sentry each), and the message then copies the stream's string twice; the adaptive
// controller reads map/octomap every 5 s, and in the tactical centre that cost ~50 ms per
// sample. Same bytes (tested against writeBinaryData).
#include <cstdint>
#include <vector>

namespace octomap {
class OcTree;
class OcTreeNode;
}  // namespace octomap

namespace peral::mapping {

/// Appends the tree's binary data (no header: what OcTree::readBinaryData reads) to `out`.
/// Nothing for an empty tree, as writeBinaryData.
void append_octree_binary_data(const octomap::OcTree& tree, std::vector<std::uint8_t>& out);
/// The same for the subtree under `node` (an inner node of `tree`): one contiguous piece of the
/// stream (OccupancyMapper::write_binary_data() reuses the pieces that did not change).
void append_octree_binary_node(const octomap::OcTree& tree, const octomap::OcTreeNode* node,
                               std::vector<std::uint8_t>& out);
/// The two bytes `node` contributes (first byte in the low 8 bits), before its children's.
unsigned octree_binary_record(const octomap::OcTree& tree, const octomap::OcTreeNode* node);

}  // namespace peral::mapping
