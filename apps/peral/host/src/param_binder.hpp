#pragma once
// Binds a component's `params:` YAML to the params it declares: converts each value to the
// declared type, checks choices and required values, and finds keys nobody declared.
// Errors are peral::ConfigError naming the key; ConfigLocator adds file and line.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "peral/context.hpp"

namespace peral::host {

class ParamBinder {
 public:
  /// `params`: the component's YAML map. `enforce_required`: false only for `peral components
  /// describe` (a type without a config); `peral check` enforces what `peral run` does.
  ParamBinder(const YAML::Node& params, bool enforce_required)
      : params_(params), enforce_required_(enforce_required) {}

  /// Assign the configured value (if any) through `d.assign` and remember the declaration.
  void declare(ParamDecl d, std::vector<ParamDecl>& declared) const;
  /// Throws ConfigError for the first configured key not in `declared` (with a suggestion).
  void reject_undeclared(const std::vector<ParamDecl>& declared, const std::string& type) const;

 private:
  YAML::Node params_;
  bool enforce_required_;
};

}  // namespace peral::host
