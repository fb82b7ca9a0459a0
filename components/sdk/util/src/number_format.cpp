#include "peral/util/number_format.hpp"

#include <cmath>
#include <cstdio>

namespace peral::util {

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string csv_number(double v, int decimals) {
  return std::isfinite(v) ? fixed(v, decimals) : std::string();
}

}  // namespace peral::util
