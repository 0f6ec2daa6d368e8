#pragma once
// An 8-bit RGB image in memory, rows from the top, as written to and read from PNG files.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace rj::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb; // width * height * 3 bytes, row 0 at the top

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0) {}

  // Pixel (x, y) with x to the right and y downwards from the top-left corner.
  Rgb at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(int x, int y, Rgb c) {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    rgb[i] = c.r;
    rgb[i + 1] = c.g;
    rgb[i + 2] = c.b;
  }
};

// Writes a PNG atomically (temporary file + rename): the target is either the previous file or
// the complete new one. Throws std::runtime_error naming the path on failure.
void write_png(const std::filesystem::path& path, const Image& image);

// Encodes to PNG bytes in memory.
std::vector<uint8_t> encode_png(const Image& image);

// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws std::runtime_error naming the path if
// the file is missing or is not a PNG of that kind.
Image read_png(const std::filesystem::path& path);

} // namespace rj::render
