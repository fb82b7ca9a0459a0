// The plot library writes a valid PNG with the expected size and visible content.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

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

TEST(Canvas, TextAndLinesTouchPixels) {
  Canvas c(60, 20);
  c.text(1, 1, "A1", kBlack);
  int dark = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 60; ++x) dark += c.get(x, y) == kBlack;
  EXPECT_GT(dark, 10);
  c.line(0, 19, 59, 19, Color{255, 0, 0}, 1);
  EXPECT_EQ(c.get(30, 19), (Color{255, 0, 0}));
  c.line(0, 0, 1e12, 5, kBlack);  // absurd coordinates are ignored, not looped over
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
  const auto path = (std::filesystem::temp_directory_path() / ("peral_plot_" + std::to_string(::getpid()) + ".png")).string();
  std::string why;
  ASSERT_TRUE(lp.save_png(path, 320, 240, &why)) << why;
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
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  std::filesystem::remove(path);
}
