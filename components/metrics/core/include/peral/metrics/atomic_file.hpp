#pragma once
// Results are written atomically with the shared writer (temp file, fsync, rename), so a reader
// or an interrupted run never sees half a file.
#include <string>

#include "peral/util/atomic_file.hpp"

namespace peral::metrics {

using peral::util::write_file_atomic;
bool read_file(const std::string& path, std::string& content, std::string* why = nullptr);

}  // namespace peral::metrics
