#include "peral/param_range.hpp"

#include <cmath>
#include <cstdio>

namespace peral {
namespace {

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string Range::text() const {
  return std::string(lo_open || std::isinf(lo) ? "(" : "[") + number(lo) + ", " + number(hi) +
         (hi_open || std::isinf(hi) ? ")" : "]");
}

std::string Range::violation(double v, const std::string& unit) const {
  return "must be in " + text() + (unit.empty() ? "" : " " + unit) + ", got " + number(v);
}

}  // namespace peral
