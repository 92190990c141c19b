#include "engine/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <cstring>

#include "engine/exit_codes.h"
#include "io/output_file.h"

namespace rsym {
namespace {

std::atomic<bool> g_interrupted{false};
// What an exiting handler names when no temporary is pending (set before the handler).
char g_output[4096] = "the output";

extern "C" void on_interrupt_signal(int) { g_interrupted = true; }

void write_text(const char* text) {
  ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

// Async-signal-safe: only unlink, write and _exit.
extern "C" void on_interrupt_exit(int) {
  const char* name = pending_output_name();
  remove_pending_temporaries();
  write_text("rsym: interrupted: ");
  write_text(name != nullptr ? name : g_output);
  write_text(" not written\n");
  ::_exit(kExitInterrupted);
}

void install(void (*handler)(int)) {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking reads return EINTR
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal_number, &action, nullptr);
}

}  // namespace

const std::atomic<bool>& install_interrupt_handlers() {
  install(on_interrupt_signal);
  return g_interrupted;
}

void install_exit_on_interrupt(const std::string& output) {
  const std::size_t n = std::min(output.size(), sizeof g_output - 1);
  std::memcpy(g_output, output.data(), n);
  g_output[n] = '\0';
  install(on_interrupt_exit);
}

std::string interrupted_message(const std::string& output) { return "interrupted: " + output + " not written"; }

}  // namespace rsym
