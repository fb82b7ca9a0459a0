#pragma once
// The component contract: derive from peral::Component, declare everything in configure(),
// export with PERAL_REGISTER_COMPONENT. The host dlopens lib/peral/libperal_component_<type>.so.
#include "peral/context.hpp"

namespace peral {

class Component {
 public:
  virtual ~Component() = default;
  /// Declare params, publishers, subscriptions and timers. May run in dry-run mode
  /// (`peral check`, `peral components describe`): then only declare, open nothing.
  virtual void configure(Context& ctx) = 0;
  /// Called once all components are configured, in config order.
  virtual void start() {}
  /// Called on shutdown in reverse order: flush files (maps, logs) here.
  virtual void stop() {}
};

inline constexpr int kSdkAbi = 1;

struct ComponentInfo {
  int abi;
  const char* type;
  const char* summary;
  Component* (*create)();
};

}  // namespace peral

/// Export `Class` as component type `type_name` (a string literal) with a one-line summary.
#define PERAL_REGISTER_COMPONENT(Class, type_name, summary_text)                                   \
  extern "C" __attribute__((visibility("default"))) const ::peral::ComponentInfo*                  \
  peral_component_info() {                                                                         \
    static const ::peral::ComponentInfo info{::peral::kSdkAbi, type_name, summary_text,            \
                                             []() -> ::peral::Component* { return new Class(); }}; \
    return &info;                                                                                  \
  }
