#pragma once
// A 2-D plot: series as lines, dashed lines or points, axes with nice ticks, grid, title,
// labels, legend. NaN values split a line (gaps). Rendered through cairo by Figure.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "peral/plot/color.hpp"

typedef struct _cairo cairo_t;

namespace peral::plot {

struct Rect;

struct Series {
  enum class Style { Line, Points, Dashed };
  std::string label;  ///< legend entry; empty = not in the legend
  std::vector<double> x, y;
  Color color{kBlack};
  Style style{Style::Line};
  double width{2};  ///< [px] line width or point diameter
};

class LinePlot {
 public:
  LinePlot(std::string title, std::string xlabel, std::string ylabel)
      : title_(std::move(title)), xlabel_(std::move(xlabel)), ylabel_(std::move(ylabel)) {}
  /// Add a series; a default colour is chosen from the palette when `color` is black.
  void add(Series s);
  void x_range(double lo, double hi) { xr_ = {lo, hi}; }
  void y_range(double lo, double hi) { yr_ = {lo, hi}; }
  /// Same scale on both axes (maps, trajectories).
  void equal_aspect(bool on) { equal_ = on; }
  std::size_t size() const { return series_.size(); }
  const std::vector<Series>& series() const { return series_; }
  /// Draw into `area` of a cairo context (Figure calls this for each panel).
  void render(cairo_t* cr, const Rect& area) const;
  /// One-panel figure: .png, .svg or .pdf by extension.
  bool save(const std::string& path, double width = 900, double height = 600,
            std::string* why = nullptr) const;

 private:
  std::string title_, xlabel_, ylabel_;
  std::vector<Series> series_;
  std::optional<std::pair<double, double>> xr_, yr_;
  bool equal_{false};
};

}  // namespace peral::plot
