#pragma once
// Finds and dlopens component plugins (lib/peral/libperal_component_<type>.so) by type name.
#include <map>
#include <string>
#include <vector>

#include "peral/component.hpp"

namespace peral::host {

class PluginLoader {
 public:
  explicit PluginLoader(std::vector<std::string> path);
  ~PluginLoader();
  PluginLoader(const PluginLoader&) = delete;
  PluginLoader& operator=(const PluginLoader&) = delete;

  /// Component types found on the plugin path, sorted.
  std::vector<std::string> available() const;
  /// Load (once) and return the plugin's info; throws std::runtime_error naming the type,
  /// the path searched and the available types, or the dlopen error of a broken library.
  const ComponentInfo& load(const std::string& type);
  const std::vector<std::string>& path() const { return path_; }

 private:
  std::vector<std::string> path_;
  std::map<std::string, std::pair<void*, const ComponentInfo*>> loaded_;
};

}  // namespace peral::host
