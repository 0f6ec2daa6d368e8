// The library's messages name problems, not command-line options: the same procedures run
// from C++, from scripts and from every tool, and each tool adds its own option to a
// ParameterError (tools/common/cli.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "model/parameter_error.hpp"
#include "surface/synthetic.hpp"

namespace fs = std::filesystem;

namespace {

// The string literals of a C++ source, comments removed.
std::vector<std::string> string_literals(const std::string& code) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < code.size()) {
    if (code.compare(i, 2, "//") == 0) {
      i = code.find('\n', i);
      if (i == std::string::npos) break;
    } else if (code.compare(i, 2, "/*") == 0) {
      i = code.find("*/", i);
      if (i == std::string::npos) break;
      i += 2;
    } else if (code[i] == '\'') {
      i = code.find('\'', i + (code[i + 1] == '\\' ? 3 : 2)) + 1;
    } else if (code[i] == '"') {
      std::string lit;
      for (++i; i < code.size() && code[i] != '"'; ++i) {
        if (code[i] == '\\') lit += code[i++];
        lit += code[i];
      }
      out.push_back(lit);
      ++i;
    } else {
      ++i;
    }
  }
  return out;
}

} // namespace

TEST(LibraryMessages, NoLiteralInTheLibraryNamesACommandLineOption) {
  const std::regex option(R"((^|[\s(`'])--[a-z][a-z-]+)");
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(RJ_SOURCE_DIR) / "src")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".cpp" && ext != ".hpp") continue;
    ++files;
    std::ifstream in(entry.path());
    std::stringstream code;
    code << in.rdbuf();
    for (const std::string& lit : string_literals(code.str()))
      EXPECT_FALSE(std::regex_search(lit, option))
          << fs::relative(entry.path(), RJ_SOURCE_DIR).string() << ": \"" << lit << "\"";
  }
  EXPECT_GT(files, 50u);
}

TEST(LibraryMessages, ABadParameterIsAParameterErrorNamingItsField) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = s.width = 0.01;
  s.resolution = 1e-3;
  s.wavelength = 4e-3;
  s.angle = 2.0; // rad: beyond 90°
  try {
    make_synthetic_surface(s);
    FAIL() << "an angle past 90 degrees was accepted";
  } catch (const rj::ParameterError& e) {
    EXPECT_EQ(e.parameter(), "angle");
    EXPECT_EQ(std::string(e.what()), "synthetic surface: the asperity angle must lie in [0, 90) "
                                     "degrees");
  }
}
