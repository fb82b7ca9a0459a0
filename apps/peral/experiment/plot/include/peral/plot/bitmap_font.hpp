#pragma once
// A tiny built-in 5x7 bitmap font for printable ASCII (drawn for this project).
#include <array>
#include <cstdint>

namespace peral::plot {

inline constexpr int kGlyphW = 5;
inline constexpr int kGlyphH = 7;
inline constexpr int kGlyphAdvance = 6;  ///< glyph width + 1 px spacing

/// Row bitmaps, top row first; bit 4 is the leftmost pixel. Unknown characters give a box.
const std::array<std::uint8_t, kGlyphH>& glyph(char c);

}  // namespace peral::plot
