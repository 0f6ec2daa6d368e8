#include "render/image.hpp"

#include "io/atomic_file.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

namespace rj::render {

namespace {

// VTK images have row 0 at the bottom; ours at the top.
vtkNew<vtkImageData> to_vtk(const Image& image) {
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<uint8_t*>(data->GetScalarPointer());
  const size_t row = static_cast<size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::memcpy(dst + (image.height - 1 - y) * row, image.rgb.data() + y * row, row);
  return data;
}

} // namespace

std::vector<uint8_t> encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0)
    throw std::runtime_error("cannot encode an empty image");
  auto data = to_vtk(image);
  vtkNew<vtkPNGWriter> writer;
  writer->SetWriteToMemory(1);
  writer->SetInputData(data);
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (!bytes || bytes->GetNumberOfValues() == 0) throw std::runtime_error("PNG encoding failed");
  const auto* p = bytes->GetPointer(0);
  return {p, p + bytes->GetNumberOfValues()};
}

void write_png(const std::filesystem::path& path, const Image& image) {
  const std::vector<uint8_t> bytes = encode_png(image);
  write_file_atomic(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image read_png(const std::filesystem::path& path) {
  // Read the bytes ourselves so a missing file gives the project's usual message rather than
  // VTK's error macro output.
  const std::string bytes = read_file(path);
  static constexpr std::string_view signature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 64 || std::string_view(bytes).substr(0, 8) != signature)
    throw std::runtime_error(path.string() + ": not a PNG file");
  vtkNew<vtkPNGReader> reader;
  reader->SetMemoryBuffer(bytes.data());
  reader->SetMemoryBufferLength(bytes.size());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  const int comps = data->GetNumberOfScalarComponents();
  if (data->GetScalarType() != VTK_UNSIGNED_CHAR || (comps != 3 && comps != 4) || dims[0] <= 0 ||
      dims[1] <= 0)
    throw std::runtime_error(path.string() + ": not an 8-bit RGB or RGBA PNG");
  Image image(dims[0], dims[1]);
  const auto* src = static_cast<const uint8_t*>(data->GetScalarPointer());
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* s =
          src + ((static_cast<size_t>(image.height - 1 - y) * image.width) + x) * comps;
      image.set(x, y, {s[0], s[1], s[2]});
    }
  return image;
}

} // namespace rj::render
