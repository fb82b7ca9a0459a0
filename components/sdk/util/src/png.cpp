#include "peral/util/png.hpp"

#include <png.h>

#include "peral/util/atomic_file.hpp"

namespace peral::util {
namespace {

void append(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}

// libpng reports errors by longjmp back to the setjmp here, so this function holds no C++
// object (none whose destructor the jump would skip; GCC's -Wclobbered at -O1 flagged a
// std::string's locals in the caller when the setjmp was there).
bool write_rows(png_structp png, png_infop info, int w, int h, const std::uint8_t* rgb,
                std::string* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, append, nullptr);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < h; ++r)
    png_write_row(png, const_cast<png_bytep>(rgb + 3 * std::size_t(r) * std::size_t(w)));
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

bool encode_png_rgb(int w, int h, const std::uint8_t* rgb, std::string& out, std::string* why) {
  out.clear();
  if (w <= 0 || h <= 0 || !rgb) {
    if (why) *why = "empty image";
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool ok = png && info && write_rows(png, info, w, h, rgb, &out);
  png_destroy_write_struct(&png, &info);
  if (!ok && why)
    *why = "libpng failed encoding a " + std::to_string(w) + "x" + std::to_string(h) + " image";
  return ok;
}

bool write_png_rgb(const std::string& path, int w, int h, const std::uint8_t* rgb,
                   std::string* why) {
  std::string bytes;
  if (!encode_png_rgb(w, h, rgb, bytes, why)) {
    if (why) *why = path + ": " + *why;
    return false;
  }
  return write_file_atomic(path, bytes, why);
}

}  // namespace peral::util
