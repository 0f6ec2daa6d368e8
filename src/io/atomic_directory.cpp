#include "io/atomic_directory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <system_error>

namespace rj {

namespace fs = std::filesystem;

namespace {

fs::path beside(const fs::path& dir, const char* what) {
  std::string name = "."; // built in steps: g++ 12 warns falsely (-Wrestrict) on "." + string
  name += dir.filename().string();
  name += what;
  name += std::to_string(::getpid());
  return dir.parent_path() / name;
}

// The staging folder's name in a message is the user's folder.
std::string as_user_sees(const std::string& message, const std::string& staging,
                         const std::string& dir) {
  std::string out;
  size_t from = 0;
  for (size_t at = message.find(staging); at != std::string::npos;
       at = message.find(staging, from)) {
    out.append(message, from, at - from).append(dir);
    from = at + staging.size();
  }
  return out.append(message, from, std::string::npos);
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd); // some file systems cannot sync a directory: not an error
  ::close(fd);
}

} // namespace

void write_directory_atomic(const fs::path& dir, const std::function<void(const fs::path&)>& fill,
                            const std::function<bool(const fs::path&)>& replaceable) {
  // A trailing slash leaves an empty file name; the folder is what it names.
  const fs::path target = dir.filename().empty() ? dir.parent_path() : dir;
  std::error_code ec;
  const bool exists = fs::exists(target, ec);
  if (exists && !fs::is_directory(target, ec))
    throw std::runtime_error(target.string() + ": exists and is not a folder");
  if (exists && !replaceable(target))
    throw std::runtime_error(target.string() +
                             ": exists and holds something else; give a new folder");
  if (!target.parent_path().empty() && !fs::is_directory(target.parent_path(), ec))
    throw std::runtime_error("cannot create " + target.string() + ": no folder " +
                             target.parent_path().string());
  const fs::path staging = beside(target, ".tmp."), old = beside(target, ".old.");
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec) && ec)
    throw std::runtime_error("cannot create " + target.string() + ": " + ec.message());
  try {
    fill(staging);
  } catch (const std::exception& e) {
    fs::remove_all(staging, ec);
    throw std::runtime_error(as_user_sees(e.what(), staging.string(), target.string()));
  }
  sync_directory(staging);
  if (exists && ::rename(target.c_str(), old.c_str()) != 0) {
    const std::string why = std::error_code(errno, std::generic_category()).message();
    fs::remove_all(staging, ec);
    throw std::runtime_error("cannot replace " + target.string() + ": " + why);
  }
  if (::rename(staging.c_str(), target.c_str()) != 0) {
    const std::string why = std::error_code(errno, std::generic_category()).message();
    if (exists) ::rename(old.c_str(), target.c_str());
    fs::remove_all(staging, ec);
    throw std::runtime_error("cannot create " + target.string() + ": " + why);
  }
  sync_directory(target.parent_path());
  if (exists) fs::remove_all(old, ec);
}

void create_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
}

} // namespace rj
