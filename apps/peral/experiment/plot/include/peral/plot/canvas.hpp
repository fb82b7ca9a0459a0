#pragma once
// An RGB raster with the few primitives plots need: pixels, thick lines, rectangles, text in
// the built-in bitmap font, and PNG output.
#include <cstdint>
#include <string>
#include <vector>

namespace peral::plot {

struct Color {
  std::uint8_t r{0}, g{0}, b{0};
  bool operator==(const Color&) const = default;
};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kGrey{200, 200, 200};
/// Distinct colours for series (colour-blind friendly order).
Color palette(std::size_t i);

class Canvas {
 public:
  Canvas(int width, int height, Color background = kWhite);
  int width() const { return w_; }
  int height() const { return h_; }
  void set(int x, int y, Color c);  ///< ignores pixels outside the canvas
  Color get(int x, int y) const;
  /// Line from (x0,y0) to (x1,y1) with `thickness` pixels; clipped to the clip rectangle.
  void line(double x0, double y0, double x1, double y1, Color c, int thickness = 1);
  void fill_rect(int x, int y, int w, int h, Color c);
  void rect(int x, int y, int w, int h, Color c);
  /// Copy `src` with its top-left at (x, y) (clipped).
  void blit(const Canvas& src, int x, int y);
  /// Text with its top-left at (x,y); `scale` multiplies the 5x7 glyphs; `vertical` rotates 90° ccw.
  void text(int x, int y, const std::string& s, Color c, int scale = 1, bool vertical = false);
  static int text_width(const std::string& s, int scale = 1);
  static int text_height(int scale = 1);
  /// Restrict line drawing to a rectangle (the plot area); reset with clip_all().
  void clip(int x, int y, int w, int h);
  void clip_all() { clip(0, 0, w_, h_); }
  /// PNG (8-bit RGB) via libpng, written atomically; false with `why` on failure.
  bool write_png(const std::string& path, std::string* why = nullptr) const;
  const std::vector<std::uint8_t>& rgb() const { return px_; }

 private:
  int w_, h_;
  int cx0_{0}, cy0_{0}, cx1_{0}, cy1_{0};
  std::vector<std::uint8_t> px_;
};

}  // namespace peral::plot
