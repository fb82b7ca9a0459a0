#pragma once
// Host time: integer nanoseconds so lockstep runs are exactly reproducible.
#include <cmath>
#include <cstdint>

namespace peral {

struct Time {
  std::int64_t ns{0};  ///< [ns] since the clock's epoch (sim: run start; system: Unix epoch)

  static constexpr Time from_sec(double s) {
    return Time{static_cast<std::int64_t>(std::llround(s * 1e9))};
  }
  constexpr double sec() const { return static_cast<double>(ns) * 1e-9; }
  constexpr auto operator<=>(const Time&) const = default;
  constexpr Time operator+(Time o) const { return Time{ns + o.ns}; }
  constexpr Time operator-(Time o) const { return Time{ns - o.ns}; }
};

}  // namespace peral
