// The .vtp/.pvd container: bit-exact round trips, one clear error for every kind of bad file,
// and agreement with VTK's own XML reader and writer in both directions.
#include "io/atomic_file.hpp"
#include "io/vtk_xml.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedIntArray.h>
#include <vtkUnsignedLongLongArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace rj::vtk;
using ::testing::HasSubstr;

namespace {

class VtkXml : public ::testing::Test {
protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("rj_vtk_xml_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
};

void write_bytes(const fs::path& p, const std::string& s) {
  rj::write_file_atomic(p, s);
}

// The message read_vtp gives for a file, or "" when it reads.
std::string read_error(const fs::path& p) {
  try {
    read_vtp(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

template <class T> std::vector<T> ramp(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<T> v(n);
  for (auto& x : v) {
    if constexpr (std::is_floating_point_v<T>)
      x = static_cast<T>(std::uniform_real_distribution<double>(-1e6, 1e6)(rng));
    else
      x = static_cast<T>(rng());
  }
  return v;
}

// Doubles whose bits a text or lossy format would not keep.
std::vector<double> awkward_doubles() {
  std::vector<double> v = {0.1,
                           -0.0,
                           1.0 / 3.0,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::nextafter(1.0, 2.0),
                           6.02214076e23};
  uint64_t nan_bits = 0x7ff8dead'beef0001ULL; // a NaN with a payload
  double nan;
  std::memcpy(&nan, &nan_bits, 8);
  v.push_back(nan);
  v.push_back(-2.5e-310);
  return v;
}

// 7 points; verts, lines (one polyline) and polys (a triangle and a quad); arrays of every
// type with 1, 2, 3 and 9 components on points, cells and as field data of odd lengths.
PolyData sample() {
  PolyData d;
  const size_t n = 12; // awkward_doubles() fills 4 points' coordinates exactly
  d.points = awkward_doubles();
  d.points.resize(3 * n);
  for (size_t i = 12; i < d.points.size(); ++i) d.points[i] = 0.125 * static_cast<double>(i);
  d.verts.connectivity = {0, 1, 2, 11};
  d.verts.offsets = {1, 2, 3, 4};
  d.lines.connectivity = {3, 4, 5, 6};
  d.lines.offsets = {2, 4};
  d.polys.connectivity = {0, 1, 2, 3, 4, 5, 6};
  d.polys.offsets = {3, 7};
  const size_t ncells = 8;
  uint64_t seed = 1;
  auto add_all = [&](std::vector<DataArray>& arrays, size_t tuples, const std::string& prefix) {
    for (int comps : {1, 2, 3, 9}) {
      const size_t m = tuples * static_cast<size_t>(comps);
      const std::string c = std::to_string(comps);
      arrays.push_back({prefix + "f64_" + c, comps, ramp<double>(m, seed++)});
      arrays.push_back({prefix + "f32_" + c, comps, ramp<float>(m, seed++)});
      arrays.push_back({prefix + "i32_" + c, comps, ramp<int32_t>(m, seed++)});
      arrays.push_back({prefix + "i64_" + c, comps, ramp<int64_t>(m, seed++)});
      arrays.push_back({prefix + "u8_" + c, comps, ramp<uint8_t>(m, seed++)});
      arrays.push_back({prefix + "u64_" + c, comps, ramp<uint64_t>(m, seed++)});
    }
  };
  add_all(d.point_data, n, "p_");
  add_all(d.cell_data, ncells, "c_");
  add_all(d.field_data, 5, "fd_");
  std::vector<double> awkward = awkward_doubles();
  awkward.resize(3 * n, 7.0);
  d.point_data.push_back({"awkward", 3, awkward});
  d.field_data.push_back({"time [s]", 1, std::vector<double>{0.125}});
  d.field_data.push_back({"empty", 1, std::vector<int64_t>{}});
  d.field_data.push_back({"long <&\"'> name", 4, ramp<uint64_t>(4000, 99)});
  return d;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_equal_arrays(const std::vector<DataArray>& a, const std::vector<DataArray>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].name);
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].components, b[i].components);
    ASSERT_EQ(a[i].values.index(), b[i].values.index());
    std::visit(
        [&](const auto& va) {
          using V = std::decay_t<decltype(va)>;
          EXPECT_TRUE(same_bits(va, std::get<V>(b[i].values)));
        },
        a[i].values);
  }
}

void expect_equal(const PolyData& a, const PolyData& b) {
  EXPECT_TRUE(same_bits(a.points, b.points));
  for (auto [ca, cb] : {std::pair{&a.verts, &b.verts}, std::pair{&a.lines, &b.lines},
                        std::pair{&a.polys, &b.polys}}) {
    EXPECT_EQ(ca->connectivity, cb->connectivity);
    EXPECT_EQ(ca->offsets, cb->offsets);
  }
  expect_equal_arrays(a.point_data, b.point_data);
  expect_equal_arrays(a.cell_data, b.cell_data);
  expect_equal_arrays(a.field_data, b.field_data);
}

// Rewrites one attribute value in the XML header (before the appended data).
std::string with_attr(std::string file, const std::string& from, const std::string& to) {
  const size_t at = file.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_LT(at, file.find("<AppendedData"));
  return file.replace(at, from.size(), to);
}

// Our file without its checksum element: what a file from another writer looks like, so the
// zlib and size checks are what must catch damage.
std::string without_checksum(std::string file) {
  const size_t b = file.find("<DataArray type=\"UInt64\" Name=\"rj_checksum\"");
  const size_t e = file.find("</DataArray>", b) + std::strlen("</DataArray>");
  return file.erase(b, e - b);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Round trips

TEST_F(VtkXml, RoundTripIsBitExactForEveryTypeAndComponentCount) {
  const PolyData d = sample();
  for (auto [compress, level] : {std::pair{true, -1}, std::pair{true, 9}, std::pair{false, -1}}) {
    SCOPED_TRACE(compress ? "zlib level " + std::to_string(level) : "uncompressed");
    const fs::path p = dir / "a.vtp";
    write_vtp(p, d, WriteOptions{compress, level});
    const PolyData r = read_vtp(p);
    expect_equal(d, r);
    EXPECT_EQ(r.find_field_array("rj_checksum"), nullptr); // container metadata, not data
  }
}

TEST_F(VtkXml, RoundTripOfEmptyAndLargeMultiBlockData) {
  const fs::path p = dir / "e.vtp";
  write_vtp(p, PolyData{});
  const PolyData e = read_vtp(p);
  EXPECT_EQ(e.point_count(), 0u);
  EXPECT_TRUE(e.point_data.empty() && e.field_data.empty());

  // Several compressed blocks per array, the last one full and partial.
  PolyData d;
  d.points = ramp<double>(3 * 200000, 5);
  d.point_data.push_back({"u8", 1, std::vector<uint8_t>(200000, 3)});
  d.point_data.push_back({"v", 3, ramp<float>(3 * 200000, 6)});
  d.field_data.push_back({"full_blocks", 1, std::vector<uint64_t>(4 * 32768, 42)});
  write_vtp(p, d);
  expect_equal(d, read_vtp(p));
}

TEST_F(VtkXml, TypedAccessAndLookup) {
  const PolyData d = sample();
  EXPECT_EQ(d.point_array("p_f64_3").as<double>().size(), 36u);
  EXPECT_EQ(d.point_array("p_f64_3").tuples(), 12u);
  EXPECT_EQ(d.cell_array("c_u8_9").as<uint8_t>().size(), 72u);
  EXPECT_EQ(d.field_array("time [s]").as<double>()[0], 0.125);
  EXPECT_EQ(d.find_point_array("nope"), nullptr);
  EXPECT_EQ(d.find_cell_array("nope"), nullptr);
  EXPECT_EQ(d.find_field_array("nope"), nullptr);
  try {
    (void)d.point_array("p_f32_1").as<double>();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "array 'p_f32_1' holds Float32 values, not Float64");
  }
  try {
    (void)d.field_array("missing");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "field data: missing array 'missing'");
  }
  EXPECT_THROW(d.point_array("missing"), std::runtime_error);
  EXPECT_THROW(d.cell_array("missing"), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// Writer validation: nothing is written, the old file stays

TEST_F(VtkXml, WriterRejectsInconsistentSizes) {
  const fs::path p = dir / "w.vtp";
  write_vtp(p, sample());
  const std::string before = rj::read_file(p);
  const auto expect_rejected = [&](PolyData d, const std::string& message) {
    try {
      write_vtp(p, d);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(p.string()));
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
    EXPECT_EQ(rj::read_file(p), before);
  };
  PolyData d = sample();
  d.points.push_back(1.0);
  expect_rejected(d, "37 point coordinates, not a multiple of 3");
  d = sample();
  d.point_data[0].values = std::vector<double>(11);
  expect_rejected(d, "point array 'p_f64_1' has 11 tuples, expected 12 (one per point)");
  d = sample();
  d.cell_data[1].values = std::vector<float>(9);
  expect_rejected(d, "cell array 'c_f32_1' has 9 tuples, expected 8 (one per cell)");
  d = sample();
  d.point_data[6].values = std::vector<double>(25);
  expect_rejected(d, "has 25 values, not a multiple of its 2 components");
  d = sample();
  d.field_data[0].components = 0;
  expect_rejected(d, "field array 'fd_f64_1' has 0 components");
  d = sample();
  d.lines.offsets = {3, 2};
  expect_rejected(d, "lines: offsets decrease at cell 1");
  d = sample();
  d.polys.offsets = {3, 6};
  expect_rejected(d, "polys: the last offset is 6 but connectivity has 7 entries");
  d = sample();
  d.verts.connectivity[2] = 12;
  expect_rejected(d, "verts: connectivity entry 2 is point 12, but there are 12 points");
  d = sample();
  d.verts.connectivity[0] = -1;
  expect_rejected(d, "connectivity entry 0 is point -1");
  d = sample();
  d.point_data.push_back(d.point_data[0]);
  expect_rejected(d, "two point arrays named 'p_f64_1'");
  d = sample();
  d.field_data.push_back({"rj_checksum", 1, std::vector<uint64_t>{1}});
  expect_rejected(d, "reserved");
  d = sample();
  d.field_data[0].name = "";
  expect_rejected(d, "a field array has no name");
  d = sample();
  d.field_data[0].name = "a\nb";
  expect_rejected(d, "contains a control character");

  EXPECT_THROW(write_vtp(dir / "no_such_dir" / "x.vtp", sample()), std::runtime_error);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// ---------------------------------------------------------------------------------------------
// Bad files: one line naming the file and the problem

TEST_F(VtkXml, MissingEmptyAndForeignFiles) {
  const fs::path p = dir / "x.vtp";
  EXPECT_EQ(read_error(p), p.string() + ": no such file");
  write_bytes(p, "");
  EXPECT_EQ(read_error(p), p.string() + ": empty file");

  // A binary STL renamed .vtp: 80-byte header, count, one facet.
  std::string stl(80, ' ');
  stl.replace(0, 12, "binary stl  ");
  const uint32_t count = 1;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  stl.append(50, '\0');
  write_bytes(p, stl);
  EXPECT_EQ(read_error(p), p.string() + ": not a VTK XML file");
  write_bytes(p, "solid joint\n  facet normal 0 0 1\n    outer loop\n");
  EXPECT_EQ(read_error(p), p.string() + ": not a VTK XML file");
  write_bytes(p, "<?xml version=\"1.0\"?>\n<html><body/></html>\n");
  EXPECT_EQ(read_error(p), p.string() + ": not a VTK XML file (root element <html>)");
  write_bytes(p, "<!-- x --><VTKFile type=\"PolyData\"><PolyData></Piece></PolyData></VTKFile>");
  EXPECT_THAT(read_error(p), HasSubstr("</Piece> closes <PolyData>"));

  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    std::string junk(1 + rng() % 2000, '\0');
    for (auto& c : junk) c = static_cast<char>(rng());
    if (i % 2) junk[0] = '<';
    write_bytes(p, junk);
    EXPECT_THAT(read_error(p), HasSubstr(p.string() + ": "));
  }
}

TEST_F(VtkXml, WrongDatasetTypeNamesIt) {
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  grid->SetPoints(pts);
  const fs::path p = dir / "grid.vtp";
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(p.c_str());
  w->SetInputData(grid);
  ASSERT_EQ(w->Write(), 1);
  EXPECT_EQ(read_error(p), p.string() + ": is a UnstructuredGrid file, expected PolyData");

  const fs::path pvd = dir / "s.pvd";
  write_pvd(pvd, {{0.0, "a.vtp"}});
  EXPECT_EQ(read_error(pvd), pvd.string() + ": is a Collection file, expected PolyData");
}

TEST_F(VtkXml, EveryTruncationIsReported) {
  const fs::path good = dir / "good.vtp";
  write_vtp(good, sample());
  const std::string full = rj::read_file(good);
  const size_t appended = full.find("_", full.find("<AppendedData")) + 1;
  const fs::path p = dir / "cut.vtp";
  std::vector<size_t> cuts;
  for (size_t n = 1; n < 200; ++n) cuts.push_back(n);
  for (size_t n = 200; n < full.size(); n += 97) cuts.push_back(n);
  for (size_t n = full.size() - 40; n < full.size() - 1; ++n) cuts.push_back(n);
  cuts.push_back(appended + 5);
  for (size_t n : cuts) {
    write_bytes(p, full.substr(0, n));
    const std::string e = read_error(p);
    EXPECT_THAT(e, HasSubstr(p.string() + ": truncated"))
        << "cut at " << n << " of " << full.size();
  }
  // Only the final newline missing: nothing is lost.
  write_bytes(p, full.substr(0, full.size() - 1));
  EXPECT_EQ(read_error(p), "");
}

TEST_F(VtkXml, ByteFlipsAreCaughtByTheChecksum) {
  for (bool compress : {true, false}) {
    SCOPED_TRACE(compress ? "compressed" : "uncompressed");
    const fs::path good = dir / "good.vtp";
    write_vtp(good, sample(), WriteOptions{compress, -1});
    const std::string full = rj::read_file(good);
    const size_t sum_b = full.find("<DataArray type=\"UInt64\" Name=\"rj_checksum\"");
    const size_t sum_e = full.find("</DataArray>", sum_b) + 12;
    const size_t appended = full.find("_", full.find("<AppendedData")) + 1;
    const fs::path p = dir / "flip.vtp";
    std::mt19937_64 rng(compress ? 11 : 12);
    for (int i = 0; i < 400; ++i) {
      std::string bad = full;
      // Mostly in the payload, some in the XML header.
      const size_t at = i % 4 ? appended + rng() % (full.size() - appended) : rng() % appended;
      bad[at] = static_cast<char>(bad[at] ^ (1u << (rng() % 8)));
      write_bytes(p, bad);
      const std::string e = read_error(p);
      if (at >= sum_b && at < sum_e) {
        // Flips inside the checksum element itself may also rename it away; never a crash.
        continue;
      }
      EXPECT_THAT(e, HasSubstr(p.string() + ": ")) << "flip at " << at;
      if (at >= appended && at < full.size() - 30) {
        EXPECT_THAT(e, HasSubstr("corrupt (checksum mismatch")) << "flip at " << at;
      }
    }
  }
}

TEST_F(VtkXml, DamageWithoutChecksumIsCaughtByZlibAndSizeChecks) {
  const fs::path good = dir / "good.vtp";
  PolyData d = sample();
  d.point_data.push_back({"big", 1, ramp<double>(12, 3)});
  write_vtp(good, d);
  const std::string plain = without_checksum(rj::read_file(good));
  const fs::path p = dir / "bad.vtp";
  write_bytes(p, plain);
  ASSERT_EQ(read_error(p), "");
  const size_t appended = plain.find("_", plain.find("<AppendedData")) + 1;

  // A flipped byte inside the first compressed block (after its 4-word header).
  std::string bad = plain;
  bad[appended + 32 + 10] ^= 0x20;
  write_bytes(p, bad);
  EXPECT_THAT(read_error(p), HasSubstr(": corrupt: field array 'fd_f64_1': zlib error in block 0"));

  write_bytes(p, with_attr(plain, "offset=\"0\"", "offset=\"99999999\""));
  EXPECT_THAT(read_error(p), HasSubstr("offset out of range"));
  write_bytes(p, with_attr(plain, "NumberOfPoints=\"12\"", "NumberOfPoints=\"99999999999999\""));
  EXPECT_THAT(read_error(p), HasSubstr(": corrupt: points holds 288 bytes, expected"));
  write_bytes(p, with_attr(plain, "NumberOfPoints=\"12\"", "NumberOfPoints=\"x\""));
  EXPECT_THAT(read_error(p), HasSubstr("NumberOfPoints=\"x\", not a non-negative integer"));
  write_bytes(p, with_attr(plain, "compressor=\"vtkZLibDataCompressor\"",
                           "compressor=\"vtkLZ4DataCompressor\""));
  EXPECT_THAT(read_error(p), HasSubstr("unsupported: compressor vtkLZ4DataCompressor"));
  // A header word claiming 2^60 blocks must not allocate.
  bad = plain;
  const uint64_t huge = uint64_t{1} << 60;
  std::memcpy(bad.data() + appended, &huge, 8);
  write_bytes(p, bad);
  EXPECT_THAT(read_error(p), HasSubstr("offset out of range"));
  // Every truncation of the appended data, the tail restored so only sizes can tell.
  const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
  for (size_t n = appended; n < plain.size() - tail.size(); n += 61) {
    write_bytes(p, plain.substr(0, n) + tail);
    EXPECT_THAT(read_error(p), HasSubstr(p.string() + ": corrupt")) << n;
  }
  // Byte flips in the XML header: an error or a file that still parses, never a crash.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 300; ++i) {
    bad = plain;
    const size_t at = rng() % appended;
    bad[at] = static_cast<char>(rng());
    write_bytes(p, bad);
    (void)read_error(p);
  }
}

// ---------------------------------------------------------------------------------------------
// VTK's reader reads our files

namespace {

struct VtkErrors {
  vtkNew<vtkCallbackCommand> cb;
  int count = 0;
  std::string last;
  explicit VtkErrors(vtkObject* o) {
    cb->SetClientData(this);
    cb->SetCallback([](vtkObject*, unsigned long, void* self, void* data) {
      auto* me = static_cast<VtkErrors*>(self);
      ++me->count;
      if (data) me->last = static_cast<const char*>(data);
    });
    o->AddObserver(vtkCommand::ErrorEvent, cb);
    o->AddObserver(vtkCommand::WarningEvent, cb);
  }
};

template <class T> int vtk_type_of() {
  if constexpr (std::is_same_v<T, double>) return VTK_DOUBLE;
  if constexpr (std::is_same_v<T, float>) return VTK_FLOAT;
  if constexpr (std::is_same_v<T, int32_t>) return VTK_INT;
  if constexpr (std::is_same_v<T, int64_t>) return VTK_LONG_LONG;
  if constexpr (std::is_same_v<T, uint8_t>) return VTK_UNSIGNED_CHAR;
  if constexpr (std::is_same_v<T, uint64_t>) return VTK_UNSIGNED_LONG_LONG;
  return -1;
}

void expect_vtk_array(vtkAbstractArray* va, const DataArray& a) {
  SCOPED_TRACE(a.name);
  ASSERT_NE(va, nullptr);
  EXPECT_EQ(va->GetNumberOfComponents(), a.components);
  EXPECT_EQ(static_cast<size_t>(va->GetNumberOfTuples()), a.tuples());
  std::visit(
      [&](const auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        // VTK maps Int64 to long long or long depending on the platform; compare sizes.
        const int t = va->GetDataType();
        EXPECT_TRUE(t == vtk_type_of<T>() || (t == VTK_LONG && std::is_same_v<T, int64_t>) ||
                    (t == VTK_UNSIGNED_LONG && std::is_same_v<T, uint64_t>) ||
                    (t == VTK_ID_TYPE && std::is_same_v<T, int64_t>))
            << va->GetDataTypeAsString();
        ASSERT_EQ(static_cast<size_t>(va->GetDataTypeSize()), sizeof(T));
        EXPECT_TRUE(v.empty() ||
                    std::memcmp(va->GetVoidPointer(0), v.data(), v.size() * sizeof(T)) == 0);
      },
      a.values);
}

void expect_vtk_cells(vtkCellArray* ca, const CellArray& c) {
  ASSERT_NE(ca, nullptr);
  ASSERT_EQ(static_cast<size_t>(ca->GetNumberOfCells()), c.size());
  vtkNew<vtkIdList> ids;
  int64_t begin = 0;
  for (vtkIdType i = 0; i < ca->GetNumberOfCells(); ++i) {
    ca->GetCellAtId(i, ids);
    const int64_t end = c.offsets[static_cast<size_t>(i)];
    ASSERT_EQ(ids->GetNumberOfIds(), end - begin);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      EXPECT_EQ(ids->GetId(k), c.connectivity[static_cast<size_t>(begin + k)]);
    begin = end;
  }
}

} // namespace

TEST_F(VtkXml, VtkReaderReadsOurFiles) {
  const PolyData d = sample();
  for (bool compress : {true, false}) {
    SCOPED_TRACE(compress ? "compressed" : "uncompressed");
    const fs::path p = dir / "ours.vtp";
    write_vtp(p, d, WriteOptions{compress, -1});
    vtkNew<vtkXMLPolyDataReader> r;
    VtkErrors errors(r);
    r->SetFileName(p.c_str());
    r->Update();
    EXPECT_EQ(errors.count, 0) << errors.last;
    vtkPolyData* out = r->GetOutput();
    ASSERT_EQ(static_cast<size_t>(out->GetNumberOfPoints()), d.point_count());
    EXPECT_EQ(out->GetPoints()->GetDataType(), VTK_DOUBLE);
    EXPECT_EQ(
        std::memcmp(out->GetPoints()->GetVoidPointer(0), d.points.data(), d.points.size() * 8), 0);
    EXPECT_EQ(out->GetNumberOfVerts(), 4);
    EXPECT_EQ(out->GetNumberOfLines(), 2);
    EXPECT_EQ(out->GetNumberOfPolys(), 2);
    EXPECT_EQ(out->GetNumberOfCells(), 8);
    expect_vtk_cells(out->GetVerts(), d.verts);
    expect_vtk_cells(out->GetLines(), d.lines);
    expect_vtk_cells(out->GetPolys(), d.polys);
    EXPECT_EQ(static_cast<size_t>(out->GetPointData()->GetNumberOfArrays()), d.point_data.size());
    EXPECT_EQ(static_cast<size_t>(out->GetCellData()->GetNumberOfArrays()), d.cell_data.size());
    for (const auto& a : d.point_data)
      expect_vtk_array(out->GetPointData()->GetAbstractArray(a.name.c_str()), a);
    for (const auto& a : d.cell_data)
      expect_vtk_array(out->GetCellData()->GetAbstractArray(a.name.c_str()), a);
    for (const auto& a : d.field_data)
      expect_vtk_array(out->GetFieldData()->GetAbstractArray(a.name.c_str()), a);
    // The checksum is an ordinary field array to VTK.
    vtkAbstractArray* sum = out->GetFieldData()->GetAbstractArray("rj_checksum");
    ASSERT_NE(sum, nullptr);
    EXPECT_EQ(sum->GetNumberOfTuples(), 1);
  }
}

TEST_F(VtkXml, VtkReaderReadsParticlesOnlyAndEmptyFiles) {
  // The common case: vertex cells only, so Lines and Polys hold empty arrays.
  PolyData d;
  d.points = ramp<double>(3 * 1000, 8);
  for (int64_t i = 0; i < 1000; ++i) {
    d.verts.connectivity.push_back(i);
    d.verts.offsets.push_back(i + 1);
  }
  d.point_data.push_back({"radius [m]", 1, ramp<float>(1000, 9)});
  for (const PolyData& data : {d, PolyData{}}) {
    const fs::path p = dir / "particles.vtp";
    write_vtp(p, data);
    vtkNew<vtkXMLPolyDataReader> r;
    VtkErrors errors(r);
    r->SetFileName(p.c_str());
    r->Update();
    EXPECT_EQ(errors.count, 0) << errors.last;
    vtkPolyData* out = r->GetOutput();
    EXPECT_EQ(static_cast<size_t>(out->GetNumberOfPoints()), data.point_count());
    EXPECT_EQ(static_cast<size_t>(out->GetNumberOfVerts()), data.verts.size());
    EXPECT_EQ(out->GetNumberOfLines() + out->GetNumberOfPolys(), 0);
    if (!data.point_data.empty())
      expect_vtk_array(out->GetPointData()->GetAbstractArray("radius [m]"), data.point_data[0]);
  }
}

// ---------------------------------------------------------------------------------------------
// We read VTK's files

namespace {

template <class VtkArray, class T>
void add_vtk_array(vtkFieldData* fd, const char* name, int comps, const std::vector<T>& v) {
  vtkNew<VtkArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size() / static_cast<size_t>(comps)));
  for (size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  fd->AddArray(a);
}

struct VtkSample {
  vtkNew<vtkPolyData> poly;
  std::vector<double> pts = ramp<double>(3 * 50, 21);
  std::vector<double> vel = ramp<double>(3 * 50, 22);
  std::vector<float> radius = ramp<float>(50, 23);
  std::vector<int> side = ramp<int>(50, 24);
  std::vector<long long> id = ramp<long long>(50, 25);
  std::vector<unsigned char> flag = ramp<unsigned char>(50, 26);
  std::vector<unsigned long long> big = ramp<unsigned long long>(50, 27);
  std::vector<short> shorts = ramp<short>(50, 28);
  std::vector<unsigned int> uints = ramp<unsigned int>(50, 29);
  std::vector<double> cellv = ramp<double>(2 * 53, 30);
  std::vector<double> time = {2.5, 3.5, 4.5};

  VtkSample() {
    vtkNew<vtkPoints> p;
    p->SetDataTypeToDouble();
    for (size_t i = 0; i < 50; ++i) p->InsertNextPoint(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
    poly->SetPoints(p);
    vtkNew<vtkCellArray> verts, lines, polys;
    for (vtkIdType i = 0; i < 50; ++i) verts->InsertNextCell(1, &i);
    const vtkIdType line[] = {0, 1, 2, 3};
    lines->InsertNextCell(4, line);
    const vtkIdType tri[] = {4, 5, 6}, quad[] = {7, 8, 9, 10};
    polys->InsertNextCell(3, tri);
    polys->InsertNextCell(4, quad);
    poly->SetVerts(verts);
    poly->SetLines(lines);
    poly->SetPolys(polys);
    vtkFieldData* pd = poly->GetPointData();
    add_vtk_array<vtkDoubleArray>(pd, "velocity", 3, vel);
    add_vtk_array<vtkFloatArray>(pd, "radius", 1, radius);
    add_vtk_array<vtkIntArray>(pd, "side", 1, side);
    add_vtk_array<vtkLongLongArray>(pd, "id", 1, id);
    add_vtk_array<vtkUnsignedCharArray>(pd, "flag", 1, flag);
    add_vtk_array<vtkUnsignedLongLongArray>(pd, "big", 1, big);
    add_vtk_array<vtkShortArray>(pd, "shorts", 1, shorts);
    add_vtk_array<vtkUnsignedIntArray>(pd, "uints", 1, uints);
    add_vtk_array<vtkDoubleArray>(poly->GetCellData(), "cellv", 2, cellv);
    add_vtk_array<vtkDoubleArray>(poly->GetFieldData(), "time", 1, time);
  }

  void check(const PolyData& r) const {
    ASSERT_EQ(r.point_count(), 50u);
    EXPECT_EQ(r.points, pts);
    EXPECT_EQ(r.verts.size(), 50u);
    EXPECT_EQ(r.lines.connectivity, (std::vector<int64_t>{0, 1, 2, 3}));
    EXPECT_EQ(r.lines.offsets, (std::vector<int64_t>{4}));
    EXPECT_EQ(r.polys.connectivity, (std::vector<int64_t>{4, 5, 6, 7, 8, 9, 10}));
    EXPECT_EQ(r.polys.offsets, (std::vector<int64_t>{3, 7}));
    EXPECT_EQ(r.point_array("velocity").as<double>(), vel);
    EXPECT_EQ(r.point_array("velocity").components, 3);
    EXPECT_EQ(r.point_array("radius").as<float>(), radius);
    EXPECT_EQ(r.point_array("side").as<int32_t>(), side);
    const auto& ids = r.point_array("id").as<int64_t>();
    EXPECT_TRUE(std::equal(ids.begin(), ids.end(), id.begin(), id.end()));
    EXPECT_EQ(r.point_array("flag").as<uint8_t>(), flag);
    const auto& bigs = r.point_array("big").as<uint64_t>();
    EXPECT_TRUE(std::equal(bigs.begin(), bigs.end(), big.begin(), big.end()));
    // Narrower integer types arrive widened, values intact.
    const auto& s = r.point_array("shorts").as<int32_t>();
    EXPECT_TRUE(std::equal(s.begin(), s.end(), shorts.begin(), shorts.end()));
    const auto& u = r.point_array("uints").as<int64_t>();
    EXPECT_TRUE(std::equal(u.begin(), u.end(), uints.begin(), uints.end()));
    EXPECT_EQ(r.cell_array("cellv").as<double>(), cellv);
    EXPECT_EQ(r.cell_array("cellv").components, 2);
    EXPECT_EQ(r.field_array("time").as<double>(), time);
  }
};

} // namespace

TEST_F(VtkXml, ReadsFilesWrittenByVtk) {
  const VtkSample s;
  struct Mode {
    const char* name;
    void (*setup)(vtkXMLPolyDataWriter*);
  };
  const Mode modes[] = {
      {"appended raw zlib", [](vtkXMLPolyDataWriter* w) { w->SetEncodeAppendedData(0); }},
      {"appended base64 zlib (VTK's default)", [](vtkXMLPolyDataWriter*) {}},
      {"appended raw, no compression, UInt32 headers",
       [](vtkXMLPolyDataWriter* w) {
         w->SetEncodeAppendedData(0);
         w->SetCompressorTypeToNone();
         w->SetHeaderTypeToUInt32();
       }},
      {"appended base64, no compression, UInt32 headers",
       [](vtkXMLPolyDataWriter* w) {
         w->SetCompressorTypeToNone();
         w->SetHeaderTypeToUInt32();
       }},
      {"inline binary zlib", [](vtkXMLPolyDataWriter* w) { w->SetDataModeToBinary(); }},
      {"inline binary, no compression",
       [](vtkXMLPolyDataWriter* w) {
         w->SetDataModeToBinary();
         w->SetCompressorTypeToNone();
       }},
      {"inline binary zlib, UInt32 headers, small blocks",
       [](vtkXMLPolyDataWriter* w) {
         w->SetDataModeToBinary();
         w->SetHeaderTypeToUInt32();
         w->SetBlockSize(64);
       }},
      {"ascii", [](vtkXMLPolyDataWriter* w) { w->SetDataModeToAscii(); }},
  };
  for (const Mode& m : modes) {
    SCOPED_TRACE(m.name);
    const fs::path p = dir / "vtk.vtp";
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetFileName(p.c_str());
    w->SetInputData(s.poly);
    m.setup(w);
    ASSERT_EQ(w->Write(), 1);
    PolyData r;
    ASSERT_NO_THROW(r = read_vtp(p));
    s.check(r);
  }
}

TEST_F(VtkXml, DamagedVtkFilesGiveErrorsNotCrashes) {
  // VTK's own files carry no checksum: every inline and appended encoding is exercised on cut
  // and flipped copies (run once under -fsanitize=address,undefined too).
  const VtkSample s;
  void (*modes[])(vtkXMLPolyDataWriter*) = {
      [](vtkXMLPolyDataWriter*) {},
      [](vtkXMLPolyDataWriter* w) { w->SetEncodeAppendedData(0); },
      [](vtkXMLPolyDataWriter* w) { w->SetDataModeToBinary(); },
      [](vtkXMLPolyDataWriter* w) { w->SetDataModeToAscii(); },
  };
  std::mt19937_64 rng(17);
  for (auto setup : modes) {
    const fs::path good = dir / "vtk.vtp";
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetFileName(good.c_str());
    w->SetInputData(s.poly);
    setup(w);
    ASSERT_EQ(w->Write(), 1);
    const std::string full = rj::read_file(good);
    const fs::path p = dir / "bad.vtp";
    for (size_t n = 1; n + 12 < full.size(); n += 1 + full.size() / 150) {
      write_bytes(p, full.substr(0, n));
      EXPECT_THAT(read_error(p), HasSubstr(p.string() + ": truncated")) << n;
    }
    for (int i = 0; i < 300; ++i) {
      std::string bad = full;
      bad[rng() % bad.size()] = static_cast<char>(rng());
      write_bytes(p, bad);
      (void)read_error(p);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Collections

TEST_F(VtkXml, CollectionRoundTrip) {
  const fs::path p = dir / "series.pvd";
  const std::vector<CollectionEntry> entries = {
      {0.0, "frames/f_0000.vtp"}, {0.1, "frames/f_0001.vtp"}, {1e-7 / 3, "a&b \"c\".vtp"}};
  write_pvd(p, entries);
  const std::string text = rj::read_file(p);
  EXPECT_THAT(text, HasSubstr("<VTKFile type=\"Collection\" version=\"0.1\""));
  EXPECT_THAT(text, HasSubstr("<DataSet timestep=\"0.1\" part=\"0\" file=\"frames/f_0001.vtp\"/>"));
  const auto back = read_pvd(p);
  ASSERT_EQ(back.size(), entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(back[i].time, entries[i].time);
    EXPECT_EQ(back[i].file, entries[i].file);
  }
  EXPECT_THROW(write_pvd(p, {{std::nan(""), "x.vtp"}}), std::runtime_error);
  write_vtp(dir / "x.vtp", PolyData{});
  try {
    read_pvd(dir / "x.vtp");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a PolyData file, expected Collection"));
  }
}

// ---------------------------------------------------------------------------------------------
// Speed: a 1M-particle frame in a few seconds

TEST_F(VtkXml, MillionPointsWriteAndReadInAFewSeconds) {
  const size_t n = 1000000;
  PolyData d;
  d.points = ramp<double>(3 * n, 1);
  d.verts.connectivity.resize(n);
  d.verts.offsets.resize(n);
  for (size_t i = 0; i < n; ++i) {
    d.verts.connectivity[i] = static_cast<int64_t>(i);
    d.verts.offsets[i] = static_cast<int64_t>(i + 1);
  }
  d.point_data.push_back({"velocity [m/s]", 3, ramp<double>(3 * n, 2)});
  d.point_data.push_back({"angular velocity [rad/s]", 3, ramp<double>(3 * n, 3)});
  d.point_data.push_back({"force [N]", 3, ramp<double>(3 * n, 4)});
  d.point_data.push_back({"radius [m]", 1, ramp<double>(n, 5)});
  d.point_data.push_back({"mass [kg]", 1, ramp<double>(n, 6)});
  d.point_data.push_back({"radius_f [m]", 1, ramp<float>(n, 7)});
  std::vector<uint64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = i;
  d.point_data.push_back({"id", 1, ids});
  std::vector<uint8_t> side(n);
  for (size_t i = 0; i < n; ++i) side[i] = static_cast<uint8_t>(i % 3 == 0);
  d.point_data.push_back({"side", 1, side});
  d.point_data.push_back({"group", 1, std::vector<int32_t>(n, 2)});

  const fs::path p = dir / "big.vtp";
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  write_vtp(p, d);
  const auto t1 = clock::now();
  const PolyData r = read_vtp(p);
  const auto t2 = clock::now();
  const double w = std::chrono::duration<double>(t1 - t0).count();
  const double rd = std::chrono::duration<double>(t2 - t1).count();
  std::printf("1M points, %zu arrays: write %.2f s, read %.2f s, %.1f MB\n", d.point_data.size(), w,
              rd, static_cast<double>(fs::file_size(p)) / 1e6);
  expect_equal(d, r);
  // Generous bounds for a shared 2-core machine; the targets are about a second each.
  EXPECT_LT(w, 15.0);
  EXPECT_LT(rd, 15.0);
}
