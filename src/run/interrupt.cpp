#include "run/interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "io/atomic_file.hpp"

namespace rj {

namespace {

volatile std::sig_atomic_t requested = 0;
const char* tool_name = "rockjoint";
OnInterrupt on_first = OnInterrupt::checkpoint;

void say(const char* s) {
  if (::write(STDERR_FILENO, s, std::strlen(s)) < 0) return; // nothing more can be done
}

// Only async-signal-safe calls: unlink, write, _exit.
extern "C" void on_interrupt(int sig) {
  if (requested == 0 && on_first == OnInterrupt::checkpoint) {
    requested = sig;
    return;
  }
  if (const char* tmp = temporary_in_progress()) ::unlink(tmp);
  say(tool_name);
  say(": stopped by ");
  say(signal_name(sig));
  say(requested != 0 && on_first == OnInterrupt::checkpoint
          ? " a second time, without waiting for the checkpoint\n"
          : "; no output was written (run the command again to start over)\n");
  ::_exit(128 + sig);
}

} // namespace

void install_interrupt_handlers(const char* tool, OnInterrupt mode) {
  static bool installed = false;
  if (installed) return;
  installed = true;
  tool_name = tool;
  on_first = mode;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART; // file writes in progress go on
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interrupt_signal() {
  return requested;
}

const char* signal_name(int sig) {
  switch (sig) {
  case SIGINT:
    return "SIGINT";
  case SIGTERM:
    return "SIGTERM";
  }
  return "a signal";
}

} // namespace rj
