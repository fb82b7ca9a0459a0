#pragma once
// A figure: one or more LinePlot panels on a page, rendered by cairo with real fonts (DejaVu
// Sans through fontconfig, antialiased) to PNG, SVG or PDF — chosen by the file extension — and
// written atomically (a reader never sees half a file).
#include <string>
#include <vector>

#include "peral/plot/line_plot.hpp"

namespace peral::plot {

struct Rect {
  double x{0}, y{0}, w{0}, h{0};  ///< [px] top-left corner and size; 1 px = 1 pt in SVG/PDF
};

class Figure {
 public:
  Figure(double width, double height) : width_(width), height_(height) {}
  /// Figure title above all panels (panels then start below it).
  void title(std::string t) { title_ = std::move(t); }
  /// Add a panel; `where` is in figure coordinates.
  void add(const LinePlot& plot, Rect where) { panels_.push_back({plot, where}); }
  double width() const { return width_; }
  double height() const { return height_; }
  /// Height the figure title takes (panels below it start at this y).
  static double title_height();
  /// Write .png, .svg or .pdf; false with `why` (unknown extension, cairo or IO error).
  bool save(const std::string& path, std::string* why = nullptr) const;

 private:
  struct Panel {
    LinePlot plot;
    Rect where;
  };
  double width_, height_;
  std::string title_;
  std::vector<Panel> panels_;
};

}  // namespace peral::plot
