#include "peral/plot/canvas.hpp"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "peral/plot/bitmap_font.hpp"

namespace peral::plot {

Color palette(std::size_t i) {
  static constexpr Color kColors[] = {{0, 114, 178}, {213, 94, 0},  {0, 158, 115}, {204, 121, 167},
                                      {230, 159, 0}, {86, 180, 233}, {120, 120, 120}, {240, 228, 66}};
  return kColors[i % (sizeof kColors / sizeof kColors[0])];
}

Canvas::Canvas(int width, int height, Color bg)
    : w_(std::max(1, width)), h_(std::max(1, height)), px_(static_cast<std::size_t>(w_) * h_ * 3) {
  for (std::size_t i = 0; i < px_.size(); i += 3) {
    px_[i] = bg.r;
    px_[i + 1] = bg.g;
    px_[i + 2] = bg.b;
  }
  clip_all();
}

void Canvas::set(int x, int y, Color c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  auto* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

Color Canvas::get(int x, int y) const {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return {};
  const auto* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
  return {p[0], p[1], p[2]};
}

void Canvas::clip(int x, int y, int w, int h) {
  cx0_ = std::max(0, x);
  cy0_ = std::max(0, y);
  cx1_ = std::min(w_, x + w);
  cy1_ = std::min(h_, y + h);
}

void Canvas::line(double x0, double y0, double x1, double y1, Color c, int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Reject far-away segments early so huge coordinates cannot make the loop long.
  const double lim = 4.0 * std::max(w_, h_);
  if (std::abs(x0) > lim || std::abs(x1) > lim || std::abs(y0) > lim || std::abs(y1) > lim) return;
  // Walk the segment in pixel steps and stamp a square brush of `thickness` pixels.
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  for (int i = 0; i <= steps; ++i) {
    const double a = static_cast<double>(i) / steps;
    const int x = static_cast<int>(std::lround(x0 + a * (x1 - x0)));
    const int y = static_cast<int>(std::lround(y0 + a * (y1 - y0)));
    for (int dy = lo; dy <= hi; ++dy)
      for (int dx = lo; dx <= hi; ++dx) {
        const int px = x + dx, py = y + dy;
        if (px >= cx0_ && px < cx1_ && py >= cy0_ && py < cy1_) set(px, py, c);
      }
  }
}

void Canvas::fill_rect(int x, int y, int w, int h, Color c) {
  for (int yy = std::max(0, y); yy < std::min(h_, y + h); ++yy)
    for (int xx = std::max(0, x); xx < std::min(w_, x + w); ++xx) set(xx, yy, c);
}

void Canvas::rect(int x, int y, int w, int h, Color c) {
  fill_rect(x, y, w, 1, c);
  fill_rect(x, y + h - 1, w, 1, c);
  fill_rect(x, y, 1, h, c);
  fill_rect(x + w - 1, y, 1, h, c);
}

void Canvas::blit(const Canvas& src, int x, int y) {
  for (int yy = 0; yy < src.h_; ++yy)
    for (int xx = 0; xx < src.w_; ++xx) set(x + xx, y + yy, src.get(xx, yy));
}

int Canvas::text_width(const std::string& s, int scale) {
  return s.empty() ? 0 : (static_cast<int>(s.size()) * kGlyphAdvance - 1) * scale;
}
int Canvas::text_height(int scale) { return kGlyphH * scale; }

void Canvas::text(int x, int y, const std::string& s, Color c, int scale, bool vertical) {
  int pen = 0;
  for (char ch : s) {
    const auto& g = glyph(ch);
    for (int row = 0; row < kGlyphH; ++row)
      for (int col = 0; col < kGlyphW; ++col) {
        if (!(g[static_cast<std::size_t>(row)] & (1u << (kGlyphW - 1 - col)))) continue;
        // Vertical text reads bottom-to-top: glyph x runs up, glyph y runs right.
        const int gx = vertical ? x + row * scale : x + pen + col * scale;
        const int gy = vertical ? y - pen - col * scale : y + row * scale;
        fill_rect(gx, vertical ? gy - scale + 1 : gy, scale, scale, c);
      }
    pen += kGlyphAdvance * scale;
  }
}

namespace {

// libpng reports errors by longjmp; keep that confined to this function.
bool encode_png(std::FILE* f, int w, int h, const std::uint8_t* px) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, const_cast<png_bytep>(px + static_cast<std::size_t>(y) * w * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool Canvas::write_png(const std::string& path, std::string* why) const {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    if (why) *why = "cannot create " + tmp;
    return false;
  }
  bool ok = encode_png(f, w_, h_, px_.data());
  ok = (std::fclose(f) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    if (why) *why = "cannot write PNG " + path;
    return false;
  }
  return true;
}

}  // namespace peral::plot
