#include "surface/ply_header.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rj {

namespace {

constexpr std::array<std::string_view, 16> kTypes = {
    "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
    "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};

bool is_type(const std::string& t) {
  return std::find(kTypes.begin(), kTypes.end(), t) != kTypes.end();
}

std::vector<std::string> words(std::string_view line) {
  std::istringstream in{std::string(line)};
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

} // namespace

bool looks_like_ply(std::string_view bytes) {
  return bytes.size() >= 4 && bytes.substr(0, 3) == "ply" &&
         (bytes[3] == '\n' || bytes[3] == '\r' || bytes[3] == ' ');
}

void check_ply_header(std::string_view bytes, uint64_t file_size, const std::string& what) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(what + ": malformed PLY header: " + why);
  };
  struct Element {
    std::string name;
    uint64_t count = 0;
    int properties = 0;
  };
  std::vector<Element> elements;
  size_t at = 0;
  int line_no = 0;
  bool format = false;
  while (true) {
    const size_t eol = bytes.find('\n', at);
    if (eol == std::string_view::npos) fail("no end_header line");
    const std::string_view line = bytes.substr(at, eol - at);
    at = eol + 1;
    ++line_no;
    const std::vector<std::string> w = words(line);
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") fail("the first line is not 'ply'");
      continue;
    }
    if (w.empty()) fail(where + "empty");
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (format) fail(where + "a second format line");
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        fail(where + "not 'format ascii|binary_little_endian|binary_big_endian VERSION'");
      format = true;
      continue;
    }
    if (!format) fail(where + "'" + w[0] + "' before the format line");
    if (w[0] == "end_header") {
      if (w.size() != 1) fail(where + "'end_header' followed by more");
      break;
    }
    if (w[0] == "element") {
      uint64_t n = 0;
      if (w.size() != 3) fail(where + "not 'element NAME COUNT'");
      const auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), n);
      if (ec != std::errc() || end != w[2].data() + w[2].size())
        fail(where + "element count '" + w[2] + "' is not a whole number");
      elements.push_back({w[1], n, 0});
      continue;
    }
    if (w[0] == "property") {
      if (elements.empty()) fail(where + "a property before any element");
      const bool list = w.size() >= 2 && w[1] == "list";
      if (list ? (w.size() != 5 || !is_type(w[2]) || !is_type(w[3]))
               : (w.size() != 3 || !is_type(w[1])))
        fail(where +
             "not 'property TYPE NAME' nor 'property list TYPE TYPE NAME' with known types");
      ++elements.back().properties;
      continue;
    }
    fail(where + "unknown keyword '" + w[0] + "'");
  }
  // Every element with a property takes at least one byte (binary) or character (ascii).
  const uint64_t body = file_size > at ? file_size - at : 0;
  for (const Element& e : elements)
    if (e.properties > 0 && e.count > body)
      fail("element '" + e.name + "' counts " + std::to_string(e.count) + " but the file holds " +
           std::to_string(body) + " bytes after the header");
}

} // namespace rj
