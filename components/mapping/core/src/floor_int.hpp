#pragma once
// floor() to an integer without the libm call (GCC emits one per std::floor without SSE4.1):
// the same value as static_cast<std::int64_t>(std::floor(t)) for every finite |t| < 2^62.
#include <cstdint>

namespace peral::mapping {

inline std::int64_t floor_int(double t) {
  const auto i = static_cast<std::int64_t>(t);  // truncates toward zero
  return i - (t < static_cast<double>(i) ? 1 : 0);
}

}  // namespace peral::mapping
