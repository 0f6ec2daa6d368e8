#pragma once
// A reader of outside input that this project does not own (assimp) run in a child process, so
// that a file that crashes it, aborts it or sends it into an endless loop gives one error line
// instead of killing or hanging the tool. Fuzzing found all three in assimp 5.2.
#include <functional>
#include <string>

namespace rj {

// Runs produce() in a forked child and returns the bytes it returned. Throws std::runtime_error:
// with produce()'s own message when it threw; "stopped by signal N (name)" when the child
// crashed or aborted; "did not finish within T s" (the child is killed) after timeout_s. Call it
// where no other thread holds a lock the child would need (before any parallel region runs).
std::string run_isolated(const std::function<std::string()>& produce, double timeout_s);

} // namespace rj
