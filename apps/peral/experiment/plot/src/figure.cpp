#include "peral/plot/figure.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "peral/util/atomic_file.hpp"
#include "peral/util/png.hpp"
#include "text.hpp"

namespace peral::plot {
namespace {

constexpr double kFigureTitleSize = 17;

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

bool ends_with(const std::string& s, const char* tail) {
  const std::string t(tail);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

}  // namespace

double Figure::title_height() {
  return kFigureTitleSize + 16;
}

bool Figure::save(const std::string& path, std::string* why) const {
  enum class Kind { Png, Svg, Pdf } kind;
  if (ends_with(path, ".png"))
    kind = Kind::Png;
  else if (ends_with(path, ".svg"))
    kind = Kind::Svg;
  else if (ends_with(path, ".pdf"))
    kind = Kind::Pdf;
  else {
    if (why) *why = path + ": unknown plot format (use .png, .svg or .pdf)";
    return false;
  }
  // Everything is rendered into memory first, then written with one atomic rename.
  std::string bytes;
  cairo_surface_t* surface = nullptr;
  if (kind == Kind::Png)
    surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, int(width_), int(height_));
  else if (kind == Kind::Svg)
    surface = cairo_svg_surface_create_for_stream(append, &bytes, width_, height_);
  else
    surface = cairo_pdf_surface_create_for_stream(append, &bytes, width_, height_);
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> own(
      surface, cairo_surface_destroy);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  if (!title_.empty())
    draw_text(cr, title_, fitting_size(cr, title_, kFigureTitleSize, width_ - 20, true), width_ / 2,
              8, Anchor::TopCenter, kBlack, true);
  for (const auto& p : panels_) p.plot.render(cr, p.where);
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  if (kind != Kind::Png) {
    cairo_surface_finish(surface);  // SVG/PDF bytes are complete only after finish
    if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface);
  }
  if (st != CAIRO_STATUS_SUCCESS) {
    if (why) *why = path + ": cairo: " + cairo_status_to_string(st);
    return false;
  }
  if (kind == Kind::Png) {
    // cairo's RGB24 pixels are native-endian 0x00RRGGBB words; the PNG encoder takes RGB bytes.
    const int w = cairo_image_surface_get_width(surface),
              h = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    std::vector<std::uint8_t> rgb(3 * std::size_t(w) * std::size_t(h));
    for (int r = 0; r < h; ++r) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::size_t(r) * stride);
      for (int c = 0; c < w; ++c) {
        const std::uint32_t px = row[c];
        std::uint8_t* o = &rgb[3 * (std::size_t(r) * w + c)];
        o[0] = std::uint8_t(px >> 16), o[1] = std::uint8_t(px >> 8), o[2] = std::uint8_t(px);
      }
    }
    return util::write_png_rgb(path, w, h, rgb.data(), why);
  }
  return util::write_file_atomic(path, bytes, why);
}

}  // namespace peral::plot
