#pragma once
// SIGINT and SIGTERM stop a long run cleanly. A tool with checkpoints finishes its step,
// writes one, says how to resume and exits with 128 + the signal; a tool without (a genesis,
// a calibration) stops at once, leaving no half-written file and saying so in one line. A
// second signal always exits at once.

namespace rj {

enum class OnInterrupt {
  checkpoint, // the first signal is only noted (interrupt_signal); the run stops at a step
  exit_now,   // the first signal ends the process
};

// Installs the handlers for the tool of that name (a string that lives as long as the
// process); later calls do nothing.
void install_interrupt_handlers(const char* tool, OnInterrupt mode);

// The signal that asked the run to stop, or 0.
int interrupt_signal();

// The signal's name ("SIGINT", "SIGTERM").
const char* signal_name(int sig);

} // namespace rj
