#include "io/isolated.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace rj {

namespace {

// The child's answer: one byte (0 bytes follow, 1 an error message follows), then the bytes.
void answer(int fd, char kind, const std::string& bytes) {
  std::string all(1, kind);
  all += bytes;
  size_t done = 0;
  while (done < all.size()) {
    const ssize_t n = ::write(fd, all.data() + done, all.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(3);
    done += static_cast<size_t>(n);
  }
}

// The last line the child wrote on stderr (assimp's own account of an abort), trimmed.
std::string last_line(const std::string& err) {
  size_t end = err.find_last_not_of(" \r\n");
  if (end == std::string::npos) return {};
  const size_t begin = err.rfind('\n', end);
  std::string line = err.substr(begin == std::string::npos ? 0 : begin + 1,
                                end + 1 - (begin == std::string::npos ? 0 : begin + 1));
  if (line.size() > 200) line = line.substr(0, 200) + "...";
  return line;
}

} // namespace

std::string run_isolated(const std::function<std::string()>& produce, double timeout_s) {
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(e));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    for (int fd : {out[0], out[1], err[0], err[1]}) ::close(fd);
    throw std::runtime_error(std::string("cannot start a reader process: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(out[0]);
    ::close(err[0]);
    ::dup2(err[1], STDERR_FILENO); // the parent tells what the reader said, in its one line
    // The child dies of its own faults plainly, for the parent to report: not through handlers
    // it inherited (a tool's interrupt handling, a sanitizer's or fuzzer's crash reports).
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGINT, SIGTERM})
      ::signal(sig, SIG_DFL);
    ::close(err[1]);
    try {
      answer(out[1], 0, produce());
    } catch (const std::exception& e) {
      answer(out[1], 1, e.what());
    }
    ::close(out[1]);
    ::_exit(0); // no destructors or exit handlers of the parent's objects run twice
  }
  ::close(out[1]);
  ::close(err[1]);
  std::string got, said;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[1 << 16];
  pollfd p[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open = 2;
  while (open > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    const int ready = ::poll(p, 2, static_cast<int>(std::min<long long>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (p[k].fd < 0 || !(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(p[k].fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        ::close(p[k].fd);
        p[k].fd = -1;
        --open;
        continue;
      }
      (k == 0 ? got : said).append(buffer, static_cast<size_t>(n));
      if (said.size() > (1 << 20)) said.erase(0, said.size() - 4096); // keep the end only
    }
  }
  for (const pollfd& q : p)
    if (q.fd >= 0) ::close(q.fd);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string line = last_line(said);
  const std::string because = line.empty() ? "" : ": " + line;
  if (timed_out) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", timeout_s);
    throw std::runtime_error(std::string("did not finish within ") + t + " s");
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw std::runtime_error("stopped by signal " + std::to_string(sig) + " (" + ::strsignal(sig) +
                             ")" + because);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || got.empty())
    throw std::runtime_error("stopped with exit code " + std::to_string(WEXITSTATUS(status)) +
                             because);
  if (got[0] == 1) throw std::runtime_error(got.substr(1));
  return got.substr(1);
}

} // namespace rj
