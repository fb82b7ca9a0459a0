#pragma once
#include <stdexcept>
#include <string>

namespace peral {

/// A configuration problem. `key` names the offending param (the host adds file and line).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& what)
      : std::runtime_error(what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace peral
