// A reader run in a child process (io/isolated): its crash, abort or endless loop is an error
// line for the caller, who goes on.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "io/isolated.hpp"

namespace rj {
namespace {

std::string failure(const std::function<std::string()>& produce, double timeout_s = 30.0) {
  try {
    run_isolated(produce, timeout_s);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Isolated, TheChildsBytesComeBackWhole) {
  std::string big(3 << 20, '\0'); // larger than a pipe's buffer
  for (size_t k = 0; k < big.size(); ++k) big[k] = static_cast<char>(k * 7919 % 251);
  EXPECT_EQ(run_isolated([&] { return big; }, 30.0), big);
  EXPECT_EQ(run_isolated([] { return std::string(); }, 30.0), "");
}

TEST(Isolated, AThrowCrashAbortOrHangIsAnErrorLine) {
  EXPECT_EQ(failure([]() -> std::string { throw std::runtime_error("no suitable reader"); }),
            "no suitable reader");
  EXPECT_EQ(failure([]() -> std::string {
              std::fputs("reader: assertion failed in triangulate\n", stderr);
              std::abort();
            }),
            "stopped by signal 6 (Aborted): reader: assertion failed in triangulate");
  EXPECT_EQ(failure([]() -> std::string {
              std::raise(SIGSEGV);
              return "";
            }),
            "stopped by signal 11 (Segmentation fault)");
  EXPECT_EQ(failure(
                []() -> std::string {
                  for (volatile bool forever = true; forever;) {
                  }
                  return "";
                },
                0.5),
            "did not finish within 0.5 s");
}

} // namespace
} // namespace rj
