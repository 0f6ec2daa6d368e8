#pragma once
// SIGINT and SIGTERM ask a long run to stop cleanly: the tool finishes its step, writes what
// lets the run go on, says how, and exits with 128 + the signal. A second signal exits at once.

namespace rj {

// Installs the handlers (once per process; later calls do nothing).
void install_interrupt_handlers();

// The signal that asked the run to stop, or 0.
int interrupt_signal();

// The signal's name ("SIGINT", "SIGTERM").
const char* signal_name(int sig);

} // namespace rj
