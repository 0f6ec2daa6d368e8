#pragma once
// A folder of outputs (a report) appears whole or not at all: filled under a temporary name
// beside it, then renamed into place, so that a full disk or a failed figure never leaves half
// a report, nor mixes a new report's files with an old one's.
#include <filesystem>
#include <functional>

namespace rj {

// Calls fill(staging) on an empty staging folder beside dir, then renames it to dir. An
// existing dir is replaced only when replaceable(dir) holds (a previous output of the same
// tool); otherwise, or on any failure, throws std::runtime_error naming dir (messages from
// fill name dir, not the staging folder) and leaves dir as it was and no staging folder.
void write_directory_atomic(const std::filesystem::path& dir,
                            const std::function<void(const std::filesystem::path&)>& fill,
                            const std::function<bool(const std::filesystem::path&)>& replaceable);

// Creates dir and its parents where missing. Throws std::runtime_error "cannot create DIR:
// reason" (read-only file system, a file in the way, ...).
void create_folder(const std::filesystem::path& dir);

} // namespace rj
