#pragma once
// A DDS Security file that cannot be used: missing, unreadable, expired, tampered or signed by
// another CA. what() names the file first, so the CLI can print it as is (exit 2).
#include <stdexcept>
#include <string>

namespace peral::security {

class SecurityError : public std::runtime_error {
 public:
  SecurityError(const std::string& file, const std::string& problem)
      : std::runtime_error(file.empty() ? problem : file + ": " + problem), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace peral::security
