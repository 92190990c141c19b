// SIGINT / SIGTERM handling shared by the long-running commands: the handler only sets a flag
// that the flow graph polls (engine/detect_graph.h), so shapes in flight cancel cleanly and
// their temporary files are removed.
#pragma once

#include <atomic>

namespace rsym {

// Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_interrupt_handlers();

}  // namespace rsym
