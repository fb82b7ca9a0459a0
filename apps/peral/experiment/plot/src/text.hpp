#pragma once
// Text through cairo's font API: one face (DejaVu Sans via fontconfig), measured before drawn,
// so layouts fit their labels.
#include <string>

#include "peral/plot/color.hpp"

typedef struct _cairo cairo_t;

namespace peral::plot {

enum class Anchor { TopCenter, BottomCenter, MiddleLeft, MiddleRight, TopLeft };

/// Make `c` cairo's current source colour.
void set_color(cairo_t* cr, Color c);
/// [px] advance width of `s` at font `size`.
double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false);
/// Largest size <= `size` (down to 8 px) at which `s` fits in `max_width`.
double fitting_size(cairo_t* cr, const std::string& s, double size, double max_width,
                    bool bold = false);
/// Draw `s` anchored at (x, y); `vertical` rotates 90 degrees counter-clockwise about the anchor.
void draw_text(cairo_t* cr, const std::string& s, double size, double x, double y, Anchor anchor,
               Color c, bool bold = false, bool vertical = false);

}  // namespace peral::plot
