#pragma once
// The near-ground band of a map/octomap sample, as GroundCoverage samples it, decoded straight
// from OcTree::writeBinaryData bytes without building the tree. Why: the adaptive excitation
// needs one bit per (x, y) voxel column ("is the leaf at one of the sample heights occupied"),
// and rebuilding the whole OcTree with readBinaryData cost ~95 ms per sample in the tactical
// centre (1.1 s of a 60 s run, more than the controller's whole 100 Hz loop).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "peral/controller/ground_coverage.hpp"

namespace peral::controller {

class NearGroundCells {
 public:
  /// Decode `data` (OcTree::writeBinaryData at `resolution` [m]). nullopt, with `why`, for bytes
  /// that are not such data (truncated, inner node below depth 16, trailing bytes).
  static std::optional<NearGroundCells> from_binary(const std::uint8_t* data, std::size_t n,
                                                    double resolution,
                                                    const GroundCoverageConfig& cfg,
                                                    std::string* why = nullptr);

  /// True when the OcTree::search(x, y, z) leaf is occupied for one of the heights
  /// GroundCoverage::compute samples (z_low + res/2, + res, ... < z_high).
  bool covered(double x, double y) const;
  double resolution() const { return resolution_; }
  /// (x, y) voxel columns marked (pruned leaves wider than kMaxExpand are kept as boxes).
  std::size_t columns() const { return columns_.size(); }

 private:
  struct Box {
    std::uint16_t x0, x1, y0, y1;  // inclusive key ranges
  };
  static constexpr std::uint32_t kMaxExpand = 16;  // voxels per side expanded into columns_
  bool key(double c, std::uint16_t& k) const;      // OcTreeBaseImpl::coordToKeyChecked

  double resolution_{0.05}, factor_{20.0};  // factor_ = 1 / resolution, as OctoMap keeps it
  std::vector<std::uint32_t> columns_;      // x key << 16 | y key, sorted, unique
  std::vector<Box> boxes_;
  friend struct NearGroundDecoder;
};

}  // namespace peral::controller
