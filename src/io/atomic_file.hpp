#pragma once
// Output files appear whole or not at all: written to a temporary beside the target,
// then renamed over it.
#include <filesystem>
#include <string_view>

namespace rj {

// Writes bytes to path atomically. Throws std::runtime_error naming the path on failure
// (no temporary is left behind).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// The temporary that write_file_atomic is writing at this moment, or nullptr: a signal
// handler that ends the process removes it, so that nothing half-written stays behind.
// Async-signal-safe. (Writes from several threads at once are not tracked.)
const char* temporary_in_progress() noexcept;

// Reads a whole file; throws std::runtime_error naming the path if it is missing or unreadable.
std::string read_file(const std::filesystem::path& path);

} // namespace rj
