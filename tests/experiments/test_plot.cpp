// The plot library writes a valid PNG with the expected size and visible content.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <filesystem>
#include <unistd.h>

#include "peral/plot/figure.hpp"
#include "peral/plot/line_plot.hpp"
#include "peral/plot/ticks.hpp"

using namespace peral::plot;

TEST(Ticks, NiceSteps) {
  const auto t = nice_ticks(0.03, 0.97, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_DOUBLE_EQ(t.lo, 0.0);
  EXPECT_NEAR(t.hi, 1.0, 1e-12);
  EXPECT_EQ(tick_label(0.4, 0.2), "0.4");
  EXPECT_EQ(tick_label(20, 10), "20");
  const auto d = nice_ticks(3, 3, 5);  // degenerate range still gives ticks
  EXPECT_GE(d.values.size(), 2u);
}

TEST(LinePlot, WritesValidPng) {
  LinePlot lp("Test plot", "x [m]", "y [m]");
  Series s;
  s.label = "sine";
  for (int i = 0; i < 200; ++i) {
    s.x.push_back(i * 0.05);
    s.y.push_back(i == 100 ? std::nan("") : std::sin(i * 0.05));
  }
  lp.add(s);
  const auto path = (std::filesystem::temp_directory_path() /
                     ("peral_plot_" + std::to_string(::getpid()) + ".png"))
                        .string();
  std::string why;
  ASSERT_TRUE(lp.save(path, 320, 240, &why)) << why;
  // Read it back with libpng: signature, size, colour type, and some non-white pixels.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_byte sig[8];
  ASSERT_EQ(std::fread(sig, 1, 8, f), 8u);
  ASSERT_EQ(png_sig_cmp(sig, 0, 8), 0);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_sig_bytes(png, 8);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  EXPECT_EQ(png_get_image_width(png, info), 320u);
  EXPECT_EQ(png_get_image_height(png, info), 240u);
  EXPECT_EQ(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
  png_bytepp rows = png_get_rows(png, info);
  int coloured = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const png_bytep p = rows[y] + 3 * x;
      coloured += (p[0] != p[1] || p[1] != p[2]);  // the series colour is not grey
    }
  EXPECT_GT(coloured, 100);
  // Antialiased text and lines: many distinct grey levels (a bitmap font has two).
  std::set<int> greys;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const png_bytep p = rows[y] + 3 * x;
      if (p[0] == p[1] && p[1] == p[2]) greys.insert(p[0]);
    }
  EXPECT_GT(greys.size(), 30u);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  std::filesystem::remove(path);
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
std::string temp(const char* ext) {
  return (std::filesystem::temp_directory_path() /
          ("peral_plot_" + std::to_string(::getpid()) + ext))
      .string();
}
}  // namespace

TEST(Figure, VectorFormatsAndPanels) {
  LinePlot a("Left panel", "t [s]", "v [m/s]"),
      b("Right panel with a long title that must shrink to fit", "x", "y");
  a.add({"a", {0, 1, 2}, {0, 1, 0}, kBlack, Series::Style::Line, 2});
  b.add({"b", {0, 1, 2}, {1, 0, 1}, kBlack, Series::Style::Dashed, 2});
  Figure f(640, 300 + Figure::title_height());
  f.title("Two panels");
  f.add(a, {0, Figure::title_height(), 320, 300});
  f.add(b, {320, Figure::title_height(), 320, 300});
  std::string why;
  const auto svg = temp(".svg"), pdf = temp(".pdf");
  ASSERT_TRUE(f.save(svg, &why)) << why;
  ASSERT_TRUE(f.save(pdf, &why)) << why;
  const std::string s = slurp(svg), p = slurp(pdf);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("640pt"), std::string::npos) << s.substr(0, 300);
  EXPECT_NE(s.find("glyph"), std::string::npos);  // text as font glyphs, not pixels
  EXPECT_EQ(p.rfind("%PDF", 0), 0u);
  std::filesystem::remove(svg);
  std::filesystem::remove(pdf);
  EXPECT_FALSE(f.save(temp(".bmp"), &why));
  EXPECT_NE(why.find("unknown plot format"), std::string::npos) << why;
  EXPECT_FALSE(f.save("/nonexistent-dir/x.png", &why));
}

TEST(LinePlot, LegendAvoidsTheData) {
  // Data fill the top-right corner (where a legend goes first); the legend moves elsewhere, so
  // the rendered series keeps its colour in the top-right area of the frame.
  LinePlot lp("Legend placement", "x", "y");
  Series s{"data in the top right", {}, {}, Color{213, 94, 0}, Series::Style::Points, 6};
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) s.x.push_back(0.7 + 0.015 * i), s.y.push_back(0.7 + 0.015 * j);
  s.x.push_back(0), s.y.push_back(0);
  lp.add(s);
  const auto path = temp(".png");
  std::string why;
  ASSERT_TRUE(lp.save(path, 400, 300, &why)) << why;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_bytepp rows = png_get_rows(png, info);
  int orange = 0;  // in the top-right quarter of the image, where the data are
  for (int y = 40; y < 120; ++y)
    for (int x = 260; x < 390; ++x) {
      const png_bytep p = rows[y] + 3 * x;
      orange += (p[0] == 213 && p[1] == 94 && p[2] == 0);
    }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  std::filesystem::remove(path);
  EXPECT_GT(orange, 2000);
}
