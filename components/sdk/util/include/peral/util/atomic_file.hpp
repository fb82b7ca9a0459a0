#pragma once
// Write a file so that a crash or kill mid-write never leaves a truncated file behind:
// write `<path>.tmp.<pid>`, flush + fsync, then rename() over `path` (atomic on POSIX).
// DDS-free, so algorithm cores (maps, metrics) use it too.
#include <functional>
#include <ostream>
#include <string>

namespace peral::util {

/// `writer` fills the stream and returns false on failure. Returns false with `why` on error
/// (the temp file is removed; an existing `path` is left untouched).
bool write_atomically(const std::string& path, const std::function<bool(std::ostream&)>& writer,
                      std::string* why = nullptr);

/// Convenience for content already in memory.
bool write_file_atomic(const std::string& path, const std::string& content,
                       std::string* why = nullptr);

}  // namespace peral::util
