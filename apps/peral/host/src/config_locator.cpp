#include "config_locator.hpp"

namespace peral::host {

std::string ConfigLocator::component(const ComponentConfig& c) const {
  return source_ + ":" + std::to_string(c.line) + ": components." + c.name;
}

std::string ConfigLocator::param(const ComponentConfig& c, const std::string& key) const {
  auto loc = [&](int line0) {
    return line0 >= 0 ? source_ + ":" + std::to_string(line0 + 1) : source_ + " (--set)";
  };
  std::string at = loc(c.line - 1);
  for (auto it = c.params.begin(); it != c.params.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) {  // never throws
      at = loc(it->first.Mark().line);
      break;
    }
  return at + ": components." + c.name + ".params." + key;
}

}  // namespace peral::host
