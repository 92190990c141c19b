#include "engine/interrupt.h"

#include <csignal>

namespace rsym {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt_signal(int) { g_interrupted = true; }

}  // namespace

const std::atomic<bool>& install_interrupt_handlers() {
  std::signal(SIGINT, on_interrupt_signal);
  std::signal(SIGTERM, on_interrupt_signal);
  return g_interrupted;
}

}  // namespace rsym
