#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace rj {

namespace {

// Closes a descriptor on every path out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::string error_text(int err) {
  return std::strerror(err);
}

char temporary_path[4096];
volatile std::sig_atomic_t temporary_active = 0;

// Marks the temporary as in progress for as long as it lives.
struct TemporaryMark {
  explicit TemporaryMark(const std::string& path) {
    if (path.size() >= sizeof temporary_path) return;
    std::memcpy(temporary_path, path.c_str(), path.size() + 1);
    temporary_active = 1;
  }
  ~TemporaryMark() { temporary_active = 0; }
};

// Makes a rename in dir durable: without it a crash may bring back the old name's target.
void sync_directory(const std::filesystem::path& dir) {
  Descriptor d{::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (d.fd >= 0) ::fsync(d.fd); // some file systems cannot sync a directory: not an error
}

} // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  const fs::path tmp = path.parent_path() / name;
  const TemporaryMark mark(tmp.string());
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  };
  {
    Descriptor out{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
    if (out.fd < 0) {
      const int err = errno;
      throw std::runtime_error("cannot write " + path.string() + ": " + error_text(err));
    }
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(out.fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(error_text(errno));
      done += static_cast<size_t>(n);
    }
    // The data reach the disk before the name does: a crash leaves the old file or the new
    // one, never a short one under the new name.
    if (::fsync(out.fd) != 0) fail(error_text(errno));
    const int fd = out.fd;
    out.fd = -1;
    if (::close(fd) != 0) fail(error_text(errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename a temporary file onto " + path.string() + ": " +
                             error_text(err));
  }
  sync_directory(path.parent_path());
}

const char* temporary_in_progress() noexcept {
  return temporary_active ? temporary_path : nullptr;
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::runtime_error(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path.string() + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open: " + std::strerror(errno));
  std::string bytes(std::filesystem::file_size(path, ec), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

} // namespace rj
