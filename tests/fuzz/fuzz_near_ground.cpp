// libFuzzer: map/octomap payloads through the adaptive controller's decoder (NearGroundCells),
// which reads the binary stream itself instead of OctoMap. It must accept exactly what the
// structural check accepts when that check consumes every byte, and answer queries anywhere.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "peral/controller/near_ground_cells.hpp"
#include "peral/util/octree_bytes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first 8 bytes (when there are more) choose the resolution; the rest is the tree.
  double res = 0.05;
  if (size > 8) {
    double r;
    std::memcpy(&r, data, 8);
    if (std::isfinite(r) && std::abs(r) >= 1e-3 && std::abs(r) <= 10.0) res = std::abs(r);
    data += 8;
    size -= 8;
  }
  peral::controller::GroundCoverageConfig cfg;
  const auto cells = peral::controller::NearGroundCells::from_binary(data, size, res, cfg);
  const auto check = peral::util::check_octree_binary_data(data, size);
  const bool check_ok = check.ok && check.consumed == size;
  if (cells.has_value() != check_ok) std::abort();
  if (cells) {
    const double xs[] = {0.0, -0.01, 1e4, -1e6, std::nan(""), 3.3e3, -1638.4, 1638.35};
    for (double x : xs)
      for (double y : xs) (void)cells->covered(x, y);
    const double c = peral::controller::GroundCoverage::compute(*cells, 0.0, 0.0, cfg);
    if (!(c >= 0.0 && c <= 1.0)) std::abort();
  }
  return 0;
}
