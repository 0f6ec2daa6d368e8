#pragma once
// What the harnesses share: the input as a file (the readers under test take paths, as the tools
// give them), and a check that stops the run the way libFuzzer reports a crash.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <string_view>
#include <unistd.h>

namespace rj::fuzz {

// The input written to a file of this process with the given extension (readers dispatch on it).
inline std::filesystem::path as_file(const uint8_t* data, size_t size,
                                     const std::string& extension) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path shm("/dev/shm");
    return std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
  }();
  const std::filesystem::path path = dir / ("rj-fuzz-" + std::to_string(getpid()) + extension);
  // Removed when the process ends normally (a replay in the suite leaves nothing behind).
  static struct Written {
    std::set<std::filesystem::path> paths;
    ~Written() {
      std::error_code ec;
      for (const auto& p : paths) std::filesystem::remove(p, ec);
    }
  } written;
  written.paths.insert(path);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// A property the reader promises failed: report it and abort, which libFuzzer records as a crash
// with its input.
[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "rj-fuzz: property broken: %s\n", what);
  std::abort();
}

} // namespace rj::fuzz
