#include "signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace peral::host::signals {
namespace {

std::atomic<int> g_signals{0};

void on_signal(int) {
  if (g_signals.fetch_add(1) >= 1) _exit(130);  // second Ctrl-C: leave now
}

}  // namespace

void install() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int received() {
  return g_signals.load();
}

}  // namespace peral::host::signals
