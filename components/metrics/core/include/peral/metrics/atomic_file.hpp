#pragma once
// Results are written atomically (temp file in the same directory, then rename), so a reader
// or an interrupted run never sees half a file.
#include <string>

namespace peral::metrics {

bool write_file_atomic(const std::string& path, const std::string& content, std::string* why = nullptr);
bool read_file(const std::string& path, std::string& content, std::string* why = nullptr);

}  // namespace peral::metrics
