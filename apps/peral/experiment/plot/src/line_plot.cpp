#include "peral/plot/line_plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "peral/plot/figure.hpp"
#include "text.hpp"
#include "peral/plot/ticks.hpp"

namespace peral::plot {
namespace {

constexpr double kTitleSize = 15, kLabelSize = 13, kTickSize = 11, kLegendSize = 11;
constexpr double kInnerPad = 8;  ///< [px] between the frame and the data, so curves never touch it

std::pair<double, double> data_range(const std::vector<Series>& ss, bool use_x) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : ss)
    for (double v : use_x ? s.x : s.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) return {0.0, 1.0};
  return {lo, hi};
}

/// Solid or 6-on-4 px dashes, as the series' style says (curves and legend keys alike).
void set_dash(cairo_t* cr, Series::Style style) {
  static const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, style == Series::Style::Dashed ? 2 : 0, 0);
}

}  // namespace

void LinePlot::add(Series s) {
  if (s.color == kBlack) s.color = palette(series_.size());
  series_.push_back(std::move(s));
}

void LinePlot::render(cairo_t* cr, const Rect& a) const {
  cairo_save(cr);
  // Step 1: ranges (configured or from data) and ticks; equal aspect widens one axis later.
  auto [x0, x1] = xr_ ? *xr_ : data_range(series_, true);
  auto [y0, y1] = yr_ ? *yr_ : data_range(series_, false);
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  Ticks tx = nice_ticks(x0, x1, 8), ty = nice_ticks(y0, y1, 6);
  if (!xr_ && !equal_) x0 = tx.lo, x1 = tx.hi;
  if (!yr_ && !equal_) y0 = ty.lo, y1 = ty.hi;

  // Step 2: layout from measured text: title on top, y tick labels + rotated y label on the left,
  // x tick labels + x label below. The title shrinks to fit the panel width rather than clip.
  double ytick_w = 0;
  for (double v : ty.values)
    ytick_w = std::max(ytick_w, text_width(cr, tick_label(v, ty.step), kTickSize));
  const double title_size = fitting_size(cr, title_, kTitleSize, a.w - 16, true);
  const double left = 10 + kLabelSize + 10 + ytick_w + 6, right = 14;
  const double top = 10 + title_size + 12, bottom = 6 + kTickSize + 10 + kLabelSize + 10;
  // Legend: sized from its entries; placed in the plot corner that covers the fewest data
  // points, or outside on the right when every corner would cover data.
  std::vector<const Series*> legend;
  double legend_w = 0;
  for (const auto& s : series_)
    if (!s.label.empty())
      legend.push_back(&s), legend_w = std::max(legend_w, text_width(cr, s.label, kLegendSize));
  const double row_h = kLegendSize + 6, box_w = legend_w + 44,
               box_h = static_cast<double>(legend.size()) * row_h + 10;

  auto frame_for = [&](double reserve_right) {
    return Rect{a.x + left, a.y + top, std::max(10.0, a.w - left - right - reserve_right),
                std::max(10.0, a.h - top - bottom)};
  };
  Rect f = frame_for(0);
  double px0 = x0, px1 = x1, py0 = y0,
         py1 = y1;  // data range mapped onto the frame (equal aspect may widen)
  auto fit = [&](const Rect& fr) {
    px0 = x0, px1 = x1, py0 = y0, py1 = y1;
    if (!equal_) return;
    const double iw = fr.w - 2 * kInnerPad, ih = fr.h - 2 * kInnerPad;
    const double s = std::max((x1 - x0) / iw, (y1 - y0) / ih), cx = 0.5 * (x0 + x1),
                 cy = 0.5 * (y0 + y1);
    px0 = cx - 0.5 * s * iw, px1 = cx + 0.5 * s * iw, py0 = cy - 0.5 * s * ih,
    py1 = cy + 0.5 * s * ih;
  };
  auto X = [&](double x) {
    return f.x + kInnerPad + (x - px0) / (px1 - px0) * (f.w - 2 * kInnerPad);
  };
  auto Y = [&](double y) {
    return f.y + f.h - kInnerPad - (y - py0) / (py1 - py0) * (f.h - 2 * kInnerPad);
  };
  fit(f);
  Rect box{};
  bool outside = false;
  if (!legend.empty()) {
    const std::array<Rect, 4> corners{
        Rect{f.x + f.w - box_w - 8, f.y + 8, box_w, box_h}, Rect{f.x + 8, f.y + 8, box_w, box_h},
        Rect{f.x + f.w - box_w - 8, f.y + f.h - box_h - 8, box_w, box_h},
        Rect{f.x + 8, f.y + f.h - box_h - 8, box_w, box_h}};
    std::size_t best_n = std::numeric_limits<std::size_t>::max();
    for (const auto& c : corners) {
      std::size_t n = 0;
      for (const auto& s : series_)
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
          const double u = X(s.x[i]), v = Y(s.y[i]);
          n += u >= c.x - 4 && u <= c.x + c.w + 4 && v >= c.y - 4 && v <= c.y + c.h + 4;
        }
      if (n < best_n) best_n = n, box = c;
    }
    if (best_n > 0 &&
        a.w > 2.5 * box_w) {  // every corner covers data: legend outside, frame narrower
      outside = true;
      f = frame_for(box_w + 10);
      fit(f);
      box = {f.x + f.w + 10, f.y, box_w, box_h};
    }
  }

  // Step 3: grid, ticks and their labels, the frame.
  cairo_set_line_width(cr, 1);
  for (double v : tx.values) {
    if (v < px0 - 1e-9 || v > px1 + 1e-9) continue;
    const double x = std::round(X(v)) + 0.5;
    set_color(cr, Color{225, 225, 225});
    cairo_move_to(cr, x, f.y), cairo_line_to(cr, x, f.y + f.h), cairo_stroke(cr);
    draw_text(cr, tick_label(v, tx.step), kTickSize, x, f.y + f.h + 6, Anchor::TopCenter, kBlack);
  }
  for (double v : ty.values) {
    if (v < py0 - 1e-9 || v > py1 + 1e-9) continue;
    const double y = std::round(Y(v)) + 0.5;
    set_color(cr, Color{225, 225, 225});
    cairo_move_to(cr, f.x, y), cairo_line_to(cr, f.x + f.w, y), cairo_stroke(cr);
    draw_text(cr, tick_label(v, ty.step), kTickSize, f.x - 6, y, Anchor::MiddleRight, kBlack);
  }
  set_color(cr, Color{60, 60, 60});
  cairo_rectangle(cr, std::round(f.x) + 0.5, std::round(f.y) + 0.5, std::round(f.w),
                  std::round(f.h));
  cairo_stroke(cr);

  // Step 4: the series, clipped to the frame.
  cairo_save(cr);
  cairo_rectangle(cr, f.x + 1, f.y + 1, f.w - 2, f.h - 2);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const auto& s : series_) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    set_color(cr, s.color);
    if (s.style == Series::Style::Points) {
      const double r = 0.5 * s.width;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        if (s.width <= 3)
          cairo_rectangle(cr, X(s.x[i]) - r, Y(s.y[i]) - r, s.width,
                          s.width);  // dense maps: cheap squares
        else
          cairo_new_sub_path(cr), cairo_arc(cr, X(s.x[i]), Y(s.y[i]), r, 0, 2 * M_PI);
      }
      cairo_fill(cr);
      continue;
    }
    cairo_set_line_width(cr, s.width);
    set_dash(cr, s.style);
    bool pen = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || std::abs(X(s.x[i])) > 1e6 ||
          std::abs(Y(s.y[i])) > 1e6) {
        pen = false;  // NaN = gap; absurd coordinates are skipped, not drawn
        continue;
      }
      if (pen)
        cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
      else
        cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
      pen = true;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  cairo_restore(cr);

  // Step 5: title, axis labels, legend.
  draw_text(cr, title_, title_size, a.x + a.w / 2, a.y + 10, Anchor::TopCenter, kBlack, true);
  draw_text(cr, xlabel_, kLabelSize, f.x + f.w / 2, a.y + a.h - 8, Anchor::BottomCenter, kBlack);
  draw_text(cr, ylabel_, kLabelSize, a.x + 10, f.y + f.h / 2, Anchor::TopCenter, kBlack, false,
            true);
  if (legend.empty()) return cairo_restore(cr);
  set_color(cr, kWhite);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_fill_preserve(cr);
  set_color(cr, outside ? kWhite : Color{150, 150, 150});
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const Series& s = *legend[i];
    const double y = box.y + 5 + row_h * (static_cast<double>(i) + 0.5);
    set_color(cr, s.color);
    if (s.style == Series::Style::Points) {
      cairo_arc(cr, box.x + 18, y, std::clamp(0.5 * s.width, 2.0, 5.0), 0, 2 * M_PI);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, std::clamp(s.width, 1.0, 4.0));
      set_dash(cr, s.style);
      cairo_move_to(cr, box.x + 6, y), cairo_line_to(cr, box.x + 30, y), cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    draw_text(cr, s.label, kLegendSize, box.x + 38, y, Anchor::MiddleLeft, kBlack);
  }
  cairo_restore(cr);
}

bool LinePlot::save(const std::string& path, double width, double height, std::string* why) const {
  Figure fig(width, height);
  fig.add(*this, {0, 0, width, height});
  return fig.save(path, why);
}

}  // namespace peral::plot
