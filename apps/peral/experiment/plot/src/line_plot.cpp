#include "peral/plot/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "peral/plot/ticks.hpp"

namespace peral::plot {
namespace {

std::pair<double, double> data_range(const std::vector<Series>& ss, bool use_x) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : ss)
    for (double v : use_x ? s.x : s.y)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  return {lo, hi};
}

}  // namespace

void LinePlot::add(Series s) {
  if (s.color == kBlack) s.color = palette(series_.size());
  series_.push_back(std::move(s));
}

void LinePlot::render(Canvas& c) const {
  // Step 1: layout — margins for title, tick labels, axis labels; legend inside the top right.
  const int left = 80, right = 20, top = 40, bottom = 55;
  int pw = c.width() - left - right, ph = c.height() - top - bottom;
  // Step 2: ranges (configured or from data) and ticks; equal aspect widens one axis.
  auto [x0, x1] = xr_ ? *xr_ : data_range(series_, true);
  auto [y0, y1] = yr_ ? *yr_ : data_range(series_, false);
  if (equal_) {
    const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph, s = std::max(sx, sy);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * pw, x1 = cx + 0.5 * s * pw;
    y0 = cy - 0.5 * s * ph, y1 = cy + 0.5 * s * ph;
  }
  const Ticks tx = nice_ticks(x0, x1, 8), ty = nice_ticks(y0, y1, 6);
  if (!xr_ && !equal_) x0 = tx.lo, x1 = tx.hi;
  if (!yr_ && !equal_) y0 = ty.lo, y1 = ty.hi;
  if (x1 - x0 < 1e-12) x1 = x0 + 1.0;
  if (y1 - y0 < 1e-12) y1 = y0 + 1.0;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return top + ph - (y - y0) / (y1 - y0) * ph; };
  // Step 3: grid, ticks and their labels.
  for (double v : tx.values) {
    if (v < x0 - 1e-9 || v > x1 + 1e-9) continue;
    const int x = static_cast<int>(std::lround(px(v)));
    c.fill_rect(x, top, 1, ph, kGrey);
    const std::string l = tick_label(v, tx.step);
    c.text(x - Canvas::text_width(l) / 2, top + ph + 6, l, kBlack);
  }
  for (double v : ty.values) {
    if (v < y0 - 1e-9 || v > y1 + 1e-9) continue;
    const int y = static_cast<int>(std::lround(py(v)));
    c.fill_rect(left, y, pw, 1, kGrey);
    const std::string l = tick_label(v, ty.step);
    c.text(left - 6 - Canvas::text_width(l), y - Canvas::text_height() / 2, l, kBlack);
  }
  c.rect(left, top, pw, ph, kBlack);
  // Step 4: the series, clipped to the plot area.
  c.clip(left + 1, top + 1, pw - 2, ph - 2);
  for (const auto& s : series_) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (s.style == Series::Style::Points) {
        const double x = px(s.x[i]), y = py(s.y[i]);
        c.line(x, y, x, y, s.color, s.width);
      } else if (i > 0 && (s.style == Series::Style::Line || (i / 4) % 2 == 0)) {
        c.line(px(s.x[i - 1]), py(s.y[i - 1]), px(s.x[i]), py(s.y[i]), s.color, s.width);
      }
    }
  }
  c.clip_all();
  // Step 5: title, axis labels, legend.
  c.text((c.width() - Canvas::text_width(title_, 2)) / 2, 10, title_, kBlack, 2);
  c.text(left + (pw - Canvas::text_width(xlabel_)) / 2, c.height() - 20, xlabel_, kBlack);
  c.text(12, top + (ph + Canvas::text_width(ylabel_)) / 2, ylabel_, kBlack, 1, true);
  int rows = 0, lw = 0;
  for (const auto& s : series_)
    if (!s.label.empty()) ++rows, lw = std::max(lw, Canvas::text_width(s.label));
  if (rows == 0) return;
  const int bw = lw + 40, bh = rows * 14 + 8, bx = left + pw - bw - 8, by = top + 8;
  c.fill_rect(bx, by, bw, bh, kWhite);
  c.rect(bx, by, bw, bh, kBlack);
  int row = 0;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    const int y = by + 8 + row++ * 14;
    c.fill_rect(bx + 6, y + 2, 22, std::max(2, std::min(s.width, 4)), s.color);
    c.text(bx + 34, y - 1, s.label, kBlack);
  }
}

bool LinePlot::save_png(const std::string& path, int width, int height, std::string* why) const {
  Canvas c(width, height);
  render(c);
  return c.write_png(path, why);
}

}  // namespace peral::plot
