// SIGINT, SIGTERM and SIGHUP handling, installed by every command that writes a file. Two modes:
//
//  * install_interrupt_handlers() (detect, batch): the handler only sets a flag that the flow
//    graph polls (engine/detect_graph.h), so shapes in flight cancel cleanly and their
//    temporary files are removed by the normal unwinding.
//  * install_exit_on_interrupt(output) (merge, eval, reclassify, export, render): the handler
//    removes every pending temporary (io/output_file.h), prints one line
//    "rsym: interrupted: FILE not written" (FILE is the file being written, else `output`)
//    and ends the process with kExitInterrupted (130) at once.
//
// Either way the exit code is 130 whatever the signal. The handlers are installed without
// SA_RESTART, so a read blocked in the kernel (a FIFO, a slow device) returns EINTR instead of
// resuming, and the command sees the interruption.
#pragma once

#include <atomic>
#include <string>

namespace rsym {

// Installs the flag-setting handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_interrupt_handlers();

// Installs the handlers that clean up and exit; `output` names what the command writes.
void install_exit_on_interrupt(const std::string& output);

// The one-line message a command prints when it stops for an interruption while writing
// `output`: "interrupted: OUTPUT not written".
std::string interrupted_message(const std::string& output);

}  // namespace rsym
