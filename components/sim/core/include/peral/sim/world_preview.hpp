#pragma once
// Top-down PNG of a world: heights shaded (ceiling hidden), tripod stations (red), start pose
// (green, with heading), ramps (orange outline + uphill arrow), the dummy (magenta box).
#include <string>

#include "peral/sim/world.hpp"

namespace peral::sim {

struct PreviewConfig {
  double pixel{0.02};    ///< [m] per pixel
  double margin{0.5};    ///< [m] around the floor
  int max_pixels{4000};  ///< per side; the pixel size grows to respect it
};

/// False with `why` on I/O errors.
bool write_world_preview(const World& world, const std::string& png_path, const PreviewConfig& cfg,
                         std::string* why);

}  // namespace peral::sim
