#pragma once
// VTK XML PolyData (.vtp) and collection (.pvd) files, written and read without VTK so the
// solver library stays light. Files open in ParaView: appended raw binary, zlib-compressed,
// little-endian, UInt64 headers.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace rj::vtk {

using ArrayValues = std::variant<std::vector<double>, std::vector<float>, std::vector<int32_t>,
                                 std::vector<int64_t>, std::vector<uint8_t>, std::vector<uint64_t>>;

struct DataArray {
  std::string name;
  int components = 1;
  ArrayValues values;

  size_t size() const; // number of scalar values
  size_t tuples() const { return components > 0 ? size() / components : 0; }
  // Typed access; throws std::runtime_error naming the array if the stored type differs.
  template <class T> const std::vector<T>& as() const;
};

struct CellArray {
  std::vector<int64_t> connectivity; // point indices of every cell, concatenated
  std::vector<int64_t> offsets;      // end of each cell in connectivity (VTK convention)
  size_t size() const { return offsets.size(); }
};

struct PolyData {
  std::vector<double> points; // x0 y0 z0 x1 y1 z1 ...
  CellArray verts, lines, polys;
  std::vector<DataArray> point_data; // one tuple per point
  std::vector<DataArray> cell_data;  // one tuple per cell: verts, then lines, then polys
  std::vector<DataArray> field_data; // arrays of any length (model-wide data)

  size_t point_count() const { return points.size() / 3; }
  // Lookup by name; nullptr when absent.
  const DataArray* find_point_array(const std::string& name) const;
  const DataArray* find_cell_array(const std::string& name) const;
  const DataArray* find_field_array(const std::string& name) const;
  // Same, but throw std::runtime_error("<what>: missing array '<name>'") when absent.
  const DataArray& point_array(const std::string& name) const;
  const DataArray& cell_array(const std::string& name) const;
  const DataArray& field_array(const std::string& name) const;
};

// Writes atomically (temporary file + rename). Throws std::runtime_error on I/O failure or on
// inconsistent sizes (an array whose tuple count does not match its points or cells).
void write_vtp(const std::filesystem::path& path, const PolyData& data);

// For callers that trade file size for speed or need uncompressed blocks (e.g. to inspect).
struct WriteOptions {
  bool compress = true; // zlib blocks (vtkZLibDataCompressor); false: raw bytes
  int level = -1;       // zlib level 1-9; -1: the measured default (see vtk_xml.cpp)
};
void write_vtp(const std::filesystem::path& path, const PolyData& data,
               const WriteOptions& options);

// Reads a .vtp written by write_vtp (and ordinary VTK-written PolyData with appended raw or
// base64, or inline ascii/base64 data). Throws std::runtime_error with one clear line naming the
// file and the problem: missing, truncated, corrupt (checksum mismatch, bad zlib stream), not VTK
// XML, or another dataset type than PolyData.
PolyData read_vtp(const std::filesystem::path& path);

// A ParaView collection: one <DataSet timestep= file=> per entry, written atomically.
struct CollectionEntry {
  double time;
  std::string file; // relative to the .pvd's folder
};
void write_pvd(const std::filesystem::path& path, const std::vector<CollectionEntry>& entries);
// Reads the entries back (same error conventions as read_vtp).
std::vector<CollectionEntry> read_pvd(const std::filesystem::path& path);

} // namespace rj::vtk
