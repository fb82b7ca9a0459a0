#pragma once
// PNG files: the one encoder (libpng) behind every image PERAL writes (world previews, plots).
#include <cstdint>
#include <string>

namespace peral::util {

/// Encode a `w` x `h` image of 8-bit RGB rows (top row first, 3 w bytes each) into `out`.
bool encode_png_rgb(int w, int h, const std::uint8_t* rgb, std::string& out,
                    std::string* why = nullptr);
/// encode_png_rgb() into `path`, atomically (write_file_atomic).
bool write_png_rgb(const std::string& path, int w, int h, const std::uint8_t* rgb,
                   std::string* why = nullptr);

}  // namespace peral::util
