#include "text.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

namespace peral::plot {
namespace {

void select(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

}  // namespace

double text_width(cairo_t* cr, const std::string& s, double size, bool bold) {
  select(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

double fitting_size(cairo_t* cr, const std::string& s, double size, double max_width, bool bold) {
  while (size > 8 && text_width(cr, s, size, bold) > max_width) size -= 0.5;
  return size;
}

void set_color(cairo_t* cr, Color c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

void draw_text(cairo_t* cr, const std::string& s, double size, double x, double y, Anchor anchor,
               Color c, bool bold, bool vertical) {
  if (s.empty()) return;
  cairo_save(cr);
  select(cr, size, bold);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = text_width(cr, s, size, bold);
  // Offsets of the text origin (left end of the baseline) from the anchor, in text coordinates.
  double dx = 0, dy = 0;
  switch (anchor) {
    case Anchor::TopCenter:
      dx = -w / 2, dy = fe.ascent;
      break;
    case Anchor::BottomCenter:
      dx = -w / 2, dy = -fe.descent;
      break;
    case Anchor::MiddleLeft:
      dx = 0, dy = 0.5 * (fe.ascent - fe.descent);
      break;
    case Anchor::MiddleRight:
      dx = -w, dy = 0.5 * (fe.ascent - fe.descent);
      break;
    case Anchor::TopLeft:
      dx = 0, dy = fe.ascent;
      break;
  }
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_move_to(cr, dx, dy);
  set_color(cr, c);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

}  // namespace peral::plot
