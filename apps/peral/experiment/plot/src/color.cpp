#include "peral/plot/color.hpp"

namespace peral::plot {

Color palette(std::size_t i) {
  static constexpr Color kColors[] = {{0, 114, 178},   {213, 94, 0},  {0, 158, 115},
                                      {204, 121, 167}, {230, 159, 0}, {86, 180, 233},
                                      {120, 120, 120}, {240, 228, 66}};
  return kColors[i % (sizeof kColors / sizeof kColors[0])];
}

}  // namespace peral::plot
