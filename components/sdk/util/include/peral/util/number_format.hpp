#pragma once
// Numbers as result files and messages print them: fixed decimals, so identical runs give
// byte-identical files.
#include <string>

namespace peral::util {

/// `v` with `decimals` digits after the point ("nan"/"inf" as printf writes them).
std::string fixed(double v, int decimals);
/// A CSV cell: fixed(v, decimals), or empty when `v` is not finite (not measured).
std::string csv_number(double v, int decimals = 6);

}  // namespace peral::util
