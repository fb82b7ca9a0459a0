#pragma once
// Maps are saved with the shared atomic writer (temp file, fsync, rename).
#include "peral/util/atomic_file.hpp"

namespace peral::mapping {
using peral::util::write_atomically;
}  // namespace peral::mapping
