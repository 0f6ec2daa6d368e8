#pragma once
// Output files appear whole or not at all: written to a temporary beside the target,
// then renamed over it.
#include <filesystem>
#include <string_view>

namespace rj {

// Writes bytes to path atomically. Throws std::runtime_error naming the path on failure
// (no temporary is left behind).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Reads a whole file; throws std::runtime_error naming the path if it is missing or unreadable.
std::string read_file(const std::filesystem::path& path);

} // namespace rj
