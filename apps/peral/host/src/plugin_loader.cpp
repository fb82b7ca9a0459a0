#include "peral/host/plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace peral::host {
namespace {
constexpr const char* kPrefix = "libperal_component_";
constexpr const char* kSuffix = ".so";
}  // namespace

PluginLoader::PluginLoader(std::vector<std::string> path) : path_(std::move(path)) {}

PluginLoader::~PluginLoader() {
  // Libraries stay mapped until the loader dies; components must be destroyed before.
  for (auto& [type, entry] : loaded_) ::dlclose(entry.first);
}

std::vector<std::string> PluginLoader::available() const {
  std::vector<std::string> out;
  for (const auto& dir : path_) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      auto f = e.path().filename().string();
      if (f.rfind(kPrefix, 0) == 0 && f.size() > 3 && f.ends_with(kSuffix))
        out.push_back(f.substr(std::char_traits<char>::length(kPrefix),
                               f.size() - std::char_traits<char>::length(kPrefix) - 3));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const ComponentInfo& PluginLoader::load(const std::string& type) {
  if (auto it = loaded_.find(type); it != loaded_.end()) return *it->second.second;
  std::string file;
  for (const auto& dir : path_) {
    auto p = std::filesystem::path(dir) / (kPrefix + type + kSuffix);
    if (std::filesystem::exists(p)) {
      file = p.string();
      break;
    }
  }
  if (file.empty()) {
    std::string avail, dirs;
    for (auto& a : available()) avail += (avail.empty() ? "" : ", ") + a;
    for (auto& d : path_) dirs += (dirs.empty() ? "" : ":") + d;
    throw std::runtime_error("unknown component type '" + type + "' (plugin path " + dirs +
                             "); available: " + (avail.empty() ? "none" : avail));
  }
  // NODELETE: libraries that keep worker threads (Embree via TBB) crash if unmapped at exit.
  void* h = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!h) throw std::runtime_error("cannot load plugin " + file + ": " + ::dlerror());
  using InfoFn = const ComponentInfo* (*)();
  auto fn = reinterpret_cast<InfoFn>(::dlsym(h, "peral_component_info"));
  if (!fn) {
    ::dlclose(h);
    throw std::runtime_error(
        "plugin " + file +
        " has no peral_component_info (not built with PERAL_REGISTER_COMPONENT)");
  }
  const ComponentInfo* info = fn();
  if (!info || info->abi != kSdkAbi) {
    ::dlclose(h);
    throw std::runtime_error("plugin " + file + " was built for another SDK ABI");
  }
  loaded_[type] = {h, info};
  return *info;
}

}  // namespace peral::host
