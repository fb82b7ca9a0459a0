#include "param_binder.hpp"

#include <algorithm>

#include "peral/host/host_config.hpp"

namespace peral::host {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

void ParamBinder::declare(ParamDecl d, std::vector<ParamDecl>& declared) const {
  for (auto& p : declared)
    if (p.key == d.key)
      throw ConfigError(d.key, "param '" + d.key + "' declared twice by the component");
  const bool given = static_cast<bool>(params_[d.key]);
  if (given) {
    const YAML::Node v = params_[d.key];
    try {
      d.assign(v);
    } catch (const YAML::Exception&) {
      throw ConfigError(d.key, "expected " + d.type + ", got '" + YAML::Dump(v) + "'");
    }
    if (!d.choices.empty()) {
      auto s = v.as<std::string>();
      if (std::find(d.choices.begin(), d.choices.end(), s) == d.choices.end())
        throw ConfigError(d.key, "'" + s + "' is not valid; valid: " + join(d.choices));
    }
  } else if (d.required && enforce_required_) {
    throw ConfigError(d.key, "missing required value (" + d.doc + ")");
  }
  if (d.validate) {
    try {
      d.validate();
    } catch (const ConfigError& e) {
      if (given) throw;
      throw ConfigError(
          d.key, std::string(e.what()) + " (the component's default: a bug in the component)");
    }
  }
  declared.push_back(std::move(d));
}

void ParamBinder::reject_undeclared(const std::vector<ParamDecl>& declared,
                                    const std::string& type) const {
  std::vector<std::string> keys;
  for (auto& p : declared) keys.push_back(p.key);
  for (auto it = params_.begin(); it != params_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : YAML::Dump(it->first);
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    auto hint = did_you_mean(key, keys);
    throw ConfigError(key, "unknown param of type '" + type + "'" +
                               (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                               "; valid: " + (keys.empty() ? "none" : join(keys)));
  }
}

}  // namespace peral::host
