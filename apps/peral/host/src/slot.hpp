#pragma once
// One loaded component inside the host: its config, instance, context, mailbox and health.
#include <spdlog/logger.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mailbox.hpp"
#include "peral/component.hpp"
#include "peral/host/host_config.hpp"

namespace peral::host {

struct Slot {
  std::string name, type;
  ComponentConfig cfg;
  std::unique_ptr<Component> comp;
  std::unique_ptr<Context> ctx;
  Mailbox box;         ///< this component's callbacks, run one at a time
  std::thread thread;  ///< threaded executor only
  std::atomic<bool> failed{false};
  std::string failure;
  std::vector<ParamDecl> params;  ///< as declared in configure()
  std::shared_ptr<spdlog::logger> log;
  std::uint64_t seed{0};
};

}  // namespace peral::host
