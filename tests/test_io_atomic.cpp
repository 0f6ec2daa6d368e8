// Output folders appear whole or not at all (io/atomic_directory).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/atomic_directory.hpp"
#include "io/atomic_file.hpp"

namespace rj {
namespace {

namespace fs = std::filesystem;

struct AtomicDirectory : ::testing::Test {
  fs::path root = fs::temp_directory_path() / ("rj_test_atomic_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::remove_all(root);
    fs::create_directories(root);
  }
  void TearDown() override { fs::remove_all(root); }
  // Entries of root besides the ones named: staging or set-aside folders left behind.
  size_t entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(root), {}));
  }
};

bool always(const fs::path&) {
  return true;
}

TEST_F(AtomicDirectory, AFilledFolderAppearsWithItsFilesAndNothingBeside) {
  const fs::path dir = root / "report";
  write_directory_atomic(
      dir, [](const fs::path& staging) { write_file_atomic(staging / "a.txt", "alpha"); }, always);
  EXPECT_EQ(read_file(dir / "a.txt"), "alpha");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicDirectory, AFailureHalfwayLeavesNoFolderAndNamesTheUsersFolder) {
  const fs::path dir = root / "report";
  try {
    write_directory_atomic(
        dir,
        [](const fs::path& staging) {
          write_file_atomic(staging / "a.txt", "alpha");
          throw std::runtime_error("cannot write " + (staging / "b.png").string() +
                                   ": No space left");
        },
        always);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + (dir / "b.png").string() + ": No space left");
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicDirectory, AnEarlierOutputIsReplacedWholeAndAFailureKeepsIt) {
  const fs::path dir = root / "report";
  fs::create_directories(dir);
  write_file_atomic(dir / "old.png", "old");
  EXPECT_THROW(write_directory_atomic(
                   dir, [](const fs::path&) { throw std::runtime_error("figure failed"); }, always),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "old.png"), "old"); // the failure left the earlier report
  write_directory_atomic(
      dir, [](const fs::path& staging) { write_file_atomic(staging / "new.png", "new"); }, always);
  EXPECT_EQ(read_file(dir / "new.png"), "new");
  EXPECT_FALSE(fs::exists(dir / "old.png")); // no stale file of the earlier report
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicDirectory, AFolderThatIsNotAnEarlierOutputIsRefusedUntouched) {
  const fs::path dir = root / "photos";
  fs::create_directories(dir);
  write_file_atomic(dir / "mine.jpg", "mine");
  bool filled = false;
  EXPECT_THROW(write_directory_atomic(
                   dir, [&](const fs::path&) { filled = true; },
                   [](const fs::path& d) { return fs::exists(d / "report.html"); }),
               std::runtime_error);
  EXPECT_FALSE(filled);
  EXPECT_EQ(read_file(dir / "mine.jpg"), "mine");
  EXPECT_THROW(create_folder(dir / "mine.jpg" / "sub"), std::runtime_error);
}

} // namespace
} // namespace rj
