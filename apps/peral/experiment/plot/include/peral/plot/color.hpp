#pragma once
// Colours for plots: RGB with 8 bits per channel and the series palette.
#include <cstddef>
#include <cstdint>

namespace peral::plot {

struct Color {
  std::uint8_t r{0}, g{0}, b{0};
  bool operator==(const Color&) const = default;
};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kGrey{200, 200, 200};
/// Distinct colours for series (Okabe-Ito, colour-blind friendly order).
Color palette(std::size_t i);

}  // namespace peral::plot
