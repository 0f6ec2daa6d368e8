#include "run/interrupt.hpp"

#include <unistd.h>

#include <csignal>

namespace rj {

namespace {

volatile std::sig_atomic_t requested = 0;

extern "C" void on_interrupt(int sig) {
  if (requested != 0) ::_exit(128 + sig); // the second: the user will not wait
  requested = sig;
}

} // namespace

void install_interrupt_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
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
