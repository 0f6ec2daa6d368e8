#include "io/vtk_xml.hpp"

#include "io/atomic_file.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <sys/mman.h>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>
#include <utility>
#include <zlib.h>

namespace rj::vtk {

// The payload is the machine's memory image, declared LittleEndian in the file.
static_assert(std::endian::native == std::endian::little, "vtk_xml assumes a little-endian host");

// ---------------------------------------------------------------------------------------------
// DataArray and PolyData members

size_t DataArray::size() const {
  return std::visit([](const auto& v) { return v.size(); }, values);
}

namespace {

template <class T> struct VtkType;
template <> struct VtkType<double> { static constexpr const char* name = "Float64"; };
template <> struct VtkType<float> { static constexpr const char* name = "Float32"; };
template <> struct VtkType<int32_t> { static constexpr const char* name = "Int32"; };
template <> struct VtkType<int64_t> { static constexpr const char* name = "Int64"; };
template <> struct VtkType<uint8_t> { static constexpr const char* name = "UInt8"; };
template <> struct VtkType<uint64_t> { static constexpr const char* name = "UInt64"; };

const char* type_name(const ArrayValues& v) {
  return std::visit(
      [](const auto& vec) {
        return VtkType<typename std::decay_t<decltype(vec)>::value_type>::name;
      },
      v);
}

const DataArray* find_in(const std::vector<DataArray>& arrays, const std::string& name) {
  for (const DataArray& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

const DataArray& get_in(const std::vector<DataArray>& arrays, const std::string& name,
                        const char* what) {
  if (const DataArray* a = find_in(arrays, name)) return *a;
  throw std::runtime_error(std::string(what) + ": missing array '" + name + "'");
}

} // namespace

template <class T> const std::vector<T>& DataArray::as() const {
  if (const auto* v = std::get_if<std::vector<T>>(&values)) return *v;
  throw std::runtime_error("array '" + name + "' holds " + type_name(values) + " values, not " +
                           VtkType<T>::name);
}
template const std::vector<double>& DataArray::as<double>() const;
template const std::vector<float>& DataArray::as<float>() const;
template const std::vector<int32_t>& DataArray::as<int32_t>() const;
template const std::vector<int64_t>& DataArray::as<int64_t>() const;
template const std::vector<uint8_t>& DataArray::as<uint8_t>() const;
template const std::vector<uint64_t>& DataArray::as<uint64_t>() const;

const DataArray* PolyData::find_point_array(const std::string& name) const {
  return find_in(point_data, name);
}
const DataArray* PolyData::find_cell_array(const std::string& name) const {
  return find_in(cell_data, name);
}
const DataArray* PolyData::find_field_array(const std::string& name) const {
  return find_in(field_data, name);
}
const DataArray& PolyData::point_array(const std::string& name) const {
  return get_in(point_data, name, "point data");
}
const DataArray& PolyData::cell_array(const std::string& name) const {
  return get_in(cell_data, name, "cell data");
}
const DataArray& PolyData::field_array(const std::string& name) const {
  return get_in(field_data, name, "field data");
}

namespace {

// ---------------------------------------------------------------------------------------------
// Shared constants

// FNV-1a 64: simple enough to re-implement anywhere that wants to verify a file, and fast
// enough (about 1 GB/s) that it costs a small fraction of the zlib time.
constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
constexpr uint64_t kFnvPrime = 0x100000001b3ULL;
uint64_t fnv1a(uint64_t h, std::string_view bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= kFnvPrime;
  }
  return h;
}

bool is_ws(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

// Where the file's content ends: trailing whitespace is not part of it (nor of the checksum),
// so an editor or a transfer that adds or strips a final newline does no harm.
size_t content_end(std::string_view bytes) {
  size_t end = bytes.size();
  while (end > 0 && is_ws(bytes[end - 1])) --end;
  return end;
}

constexpr std::string_view kChecksumName = "rj_checksum";
// Fixed width so the value can be patched in after the file is assembled.
constexpr size_t kChecksumDigits = 20;

// 256 KiB blocks: large enough that per-block zlib and header overhead is negligible, small
// enough that a 1M-point array (8-24 MB) splits into dozens of blocks for the threads.
constexpr size_t kBlockSize = size_t{1} << 18;

// zlib level 1. Measured on 1M particles with 9 arrays (random positions, velocities, radii;
// sequential ids; flags): deflate took 2-2.7x the CPU time at level 6 than at level 1, for
// files of 115.9 vs 116.2 MB: simulated doubles have near-random mantissas that no level shrinks.
constexpr int kDefaultLevel = 1;
// For such arrays even level 1's string matching is wasted: Z_RLE (runs only, then Huffman)
// deflates them about twice as fast and no larger. Arrays whose first block level 1 does shrink
// below this ratio (ids, constants, repeated patterns) keep full matching; the mix gave 115.6 MB.
constexpr double kMatchingPaysBelow = 0.85;

// ---------------------------------------------------------------------------------------------
// Writer

struct Blob {
  const unsigned char* data;
  size_t bytes;
};

template <class T> Blob blob_of(const std::vector<T>& v) {
  return {reinterpret_cast<const unsigned char*>(v.data()), v.size() * sizeof(T)};
}
Blob blob_of(const ArrayValues& v) {
  return std::visit([](const auto& vec) { return blob_of(vec); }, v);
}

void put_u64(std::string& out, uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  out.append(b, 8);
}

// One array in the appended section, in VTK's layout: either [nbytes] + raw bytes, or
// [nblocks, block size, last block size (0 = full), compressed size of each block] + blocks.
// An uninitialised buffer for large transient data, backed by transparent huge pages where the
// kernel offers them (Debian's default is "madvise"). On this VM a first touch of a 4 KiB page
// costs about 30 us, i.e. about 1 s per 100 MB; with huge pages the same touch is ~30x cheaper,
// which was the largest single cost of writing and reading a 1M-particle file.
class Buffer {
public:
  explicit Buffer(size_t bytes) : size_(bytes) {
    constexpr size_t huge = size_t{2} << 20;
    if (bytes >= 2 * huge) {
      const size_t rounded = (bytes + huge - 1) / huge * huge;
      data_ = static_cast<unsigned char*>(std::aligned_alloc(huge, rounded));
      if (data_) ::madvise(data_, rounded, MADV_HUGEPAGE); // a hint; failure is harmless
    } else {
      data_ = static_cast<unsigned char*>(std::malloc(bytes ? bytes : 1));
    }
    if (!data_) throw std::bad_alloc();
  }
  ~Buffer() { std::free(data_); }
  Buffer(Buffer&& o) noexcept : data_(std::exchange(o.data_, nullptr)), size_(o.size_) {}
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  Buffer& operator=(Buffer&&) = delete;
  unsigned char* data() const { return data_; }
  size_t size() const { return size_; }

private:
  unsigned char* data_;
  size_t size_;
};

// Same hint for a container's storage, before it is first touched.
void advise_huge(const void* p, size_t bytes) {
  if (bytes < (size_t{4} << 20)) return;
  const uintptr_t b = (reinterpret_cast<uintptr_t>(p) + 4095) & ~uintptr_t{4095};
  const uintptr_t e = (reinterpret_cast<uintptr_t>(p) + bytes) & ~uintptr_t{4095};
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
}
template <class V> void resize_fresh(V& v, size_t n) {
  v.reserve(n);
  advise_huge(v.data(), n * sizeof(typename V::value_type));
  v.resize(n);
}

// One array in the appended section, in VTK's layout: either [nbytes] + raw bytes, or
// [nblocks, block size, last block size (0 = full), compressed size of each block] + blocks.
struct EncodedBlob {
  std::string header;
  std::vector<std::pair<size_t, size_t>> blocks; // compressed: (offset in scratch, size)
  Blob raw{nullptr, 0};                          // uncompressed
  size_t size() const {
    size_t n = header.size() + raw.bytes;
    for (const auto& b : blocks) n += b.second;
    return n;
  }
};

struct Encoded {
  std::vector<EncodedBlob> blobs;
  std::unique_ptr<Buffer> scratch; // compressed blocks
};

Encoded encode(const std::vector<Blob>& blobs, bool compress, int level, const std::string& file) {
  Encoded out;
  out.blobs.resize(blobs.size());
  if (!compress) {
    for (size_t i = 0; i < blobs.size(); ++i) {
      put_u64(out.blobs[i].header, blobs[i].bytes);
      out.blobs[i].raw = blobs[i];
    }
    return out;
  }
  struct Task {
    size_t blob, block, slot;
  };
  std::vector<Task> tasks;
  size_t slots = 0;
  for (size_t i = 0; i < blobs.size(); ++i) {
    const size_t nblocks = (blobs[i].bytes + kBlockSize - 1) / kBlockSize;
    out.blobs[i].blocks.resize(nblocks);
    for (size_t k = 0; k < nblocks; ++k) {
      tasks.push_back({i, k, slots});
      slots +=
          compressBound(static_cast<uLong>(std::min(kBlockSize, blobs[i].bytes - k * kBlockSize)));
    }
  }
  out.scratch = std::make_unique<Buffer>(slots);
  unsigned char* scratch = out.scratch->data();
  std::atomic<bool> failed{false};

  // Try each array's first block with full matching to choose its strategy.
  std::vector<int> strategy(blobs.size(), Z_DEFAULT_STRATEGY);
  const long nblobs = static_cast<long>(blobs.size());
#pragma omp parallel for schedule(dynamic)
  for (long i = 0; i < nblobs; ++i) {
    const Blob& b = blobs[static_cast<size_t>(i)];
    if (b.bytes <= kBlockSize) continue; // one block: not worth a trial
    std::vector<unsigned char> trial(compressBound(static_cast<uLong>(kBlockSize)));
    uLongf n = static_cast<uLongf>(trial.size());
    if (compress2(trial.data(), &n, b.data, static_cast<uLong>(kBlockSize), level) != Z_OK)
      failed = true;
    else if (static_cast<double>(n) > kMatchingPaysBelow * static_cast<double>(kBlockSize))
      strategy[static_cast<size_t>(i)] = Z_RLE;
  }

  const long ntasks = static_cast<long>(tasks.size());
#pragma omp parallel
  {
    // One deflate state per thread, reset per block: compress2() would allocate and fault in
    // about 270 KB of fresh state for every block.
    z_stream z{};
    const bool ready = deflateInit(&z, level) == Z_OK;
    int current = Z_DEFAULT_STRATEGY;
    if (!ready) failed = true;
#pragma omp for schedule(dynamic)
    for (long t = 0; t < ntasks; ++t) {
      if (!ready) continue;
      const Task& task = tasks[static_cast<size_t>(t)];
      const Blob& b = blobs[task.blob];
      const size_t begin = task.block * kBlockSize;
      const size_t len = std::min(kBlockSize, b.bytes - begin);
      deflateReset(&z);
      z.next_in = const_cast<Bytef*>(b.data + begin);
      z.avail_in = static_cast<uInt>(len);
      z.next_out = scratch + task.slot;
      z.avail_out = static_cast<uInt>(compressBound(static_cast<uLong>(len)));
      if (strategy[task.blob] != current) {
        // After a reset nothing is pending, so this flushes nothing.
        current = strategy[task.blob];
        if (deflateParams(&z, level, current) != Z_OK) failed = true;
      }
      if (deflate(&z, Z_FINISH) != Z_STREAM_END) failed = true;
      out.blobs[task.blob].blocks[task.block] = {task.slot, static_cast<size_t>(z.total_out)};
    }
    if (ready) deflateEnd(&z);
  }
  if (failed) throw std::runtime_error(file + ": cannot write: zlib compression failed");
  for (size_t i = 0; i < blobs.size(); ++i) {
    EncodedBlob& e = out.blobs[i];
    put_u64(e.header, e.blocks.size());
    put_u64(e.header, kBlockSize);
    put_u64(e.header, blobs[i].bytes % kBlockSize);
    for (const auto& blk : e.blocks) put_u64(e.header, blk.second);
  }
  return out;
}

void append_escaped(std::string& out, std::string_view s) {
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
}

void check_name(const std::string& name, const char* section, const std::string& file) {
  if (name.empty())
    throw std::runtime_error(file + ": cannot write: a " + section + " array has no name");
  // XML 1.0 cannot carry control characters, not even as character references.
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f)
      throw std::runtime_error(file + ": cannot write: " + section + " array name '" + name +
                               "' contains a control character");
}

void check_arrays(const std::vector<DataArray>& arrays, const char* section,
                  std::optional<size_t> tuples, const char* per, const std::string& file) {
  for (size_t i = 0; i < arrays.size(); ++i) {
    const DataArray& a = arrays[i];
    check_name(a.name, section, file);
    if (a.name == kChecksumName)
      throw std::runtime_error(file + ": cannot write: the array name '" + a.name +
                               "' is reserved for the file checksum");
    for (size_t j = 0; j < i; ++j)
      if (arrays[j].name == a.name)
        throw std::runtime_error(file + ": cannot write: two " + section + " arrays named '" +
                                 a.name + "'");
    if (a.components < 1)
      throw std::runtime_error(file + ": cannot write: " + section + " array '" + a.name +
                               "' has " + std::to_string(a.components) + " components");
    if (a.size() % static_cast<size_t>(a.components) != 0)
      throw std::runtime_error(file + ": cannot write: " + section + " array '" + a.name +
                               "' has " + std::to_string(a.size()) +
                               " values, not a multiple of its " + std::to_string(a.components) +
                               " components");
    if (tuples && a.tuples() != *tuples)
      throw std::runtime_error(file + ": cannot write: " + section + " array '" + a.name +
                               "' has " + std::to_string(a.tuples()) + " tuples, expected " +
                               std::to_string(*tuples) + " (one per " + per + ")");
  }
}

void check_cells(const CellArray& c, const char* kind, size_t npoints, const std::string& file) {
  const std::string where = file + ": cannot write: " + kind + ": ";
  int64_t prev = 0;
  for (size_t i = 0; i < c.offsets.size(); ++i) {
    if (c.offsets[i] < prev)
      throw std::runtime_error(where + "offsets decrease at cell " + std::to_string(i));
    prev = c.offsets[i];
  }
  if (static_cast<uint64_t>(prev) != c.connectivity.size())
    throw std::runtime_error(where + "the last offset is " + std::to_string(prev) +
                             " but connectivity has " + std::to_string(c.connectivity.size()) +
                             " entries");
  for (size_t i = 0; i < c.connectivity.size(); ++i)
    if (c.connectivity[i] < 0 || static_cast<uint64_t>(c.connectivity[i]) >= npoints)
      throw std::runtime_error(where + "connectivity entry " + std::to_string(i) + " is point " +
                               std::to_string(c.connectivity[i]) + ", but there are " +
                               std::to_string(npoints) + " points");
}

} // namespace

void write_vtp(const std::filesystem::path& path, const PolyData& data) {
  write_vtp(path, data, WriteOptions{});
}

void write_vtp(const std::filesystem::path& path, const PolyData& data,
               const WriteOptions& options) {
  const std::string file = path.string();
  const int level = options.level < 0 ? kDefaultLevel : options.level;
  if (options.compress && (level < 1 || level > 9))
    throw std::runtime_error(file + ": cannot write: zlib level " + std::to_string(level) +
                             " is not in 1..9");
  if (data.points.size() % 3 != 0)
    throw std::runtime_error(file + ": cannot write: " + std::to_string(data.points.size()) +
                             " point coordinates, not a multiple of 3");
  const size_t npoints = data.point_count();
  const size_t ncells = data.verts.size() + data.lines.size() + data.polys.size();
  check_cells(data.verts, "verts", npoints, file);
  check_cells(data.lines, "lines", npoints, file);
  check_cells(data.polys, "polys", npoints, file);
  check_arrays(data.point_data, "point", npoints, "point", file);
  check_arrays(data.cell_data, "cell", ncells, "cell", file);
  check_arrays(data.field_data, "field", std::nullopt, "", file);

  std::vector<Blob> blobs;
  for (const auto& a : data.field_data) blobs.push_back(blob_of(a.values));
  for (const auto& a : data.point_data) blobs.push_back(blob_of(a.values));
  for (const auto& a : data.cell_data) blobs.push_back(blob_of(a.values));
  blobs.push_back(blob_of(data.points));
  for (const CellArray* c : {&data.verts, &data.lines, &data.polys}) {
    blobs.push_back(blob_of(c->connectivity));
    blobs.push_back(blob_of(c->offsets));
  }
  const Encoded encoded = encode(blobs, options.compress, level, file);
  const std::vector<EncodedBlob>& enc = encoded.blobs;
  std::vector<uint64_t> offsets(enc.size());
  uint64_t payload = 0;
  for (size_t i = 0; i < enc.size(); ++i) {
    offsets[i] = payload;
    payload += enc[i].size();
  }

  std::string x;
  size_t next = 0;
  auto array_tag = [&](const char* indent, const char* type, std::string_view name, int comps,
                       std::optional<size_t> tuples) {
    x += indent;
    x += "<DataArray type=\"";
    x += type;
    x += "\" Name=\"";
    append_escaped(x, name);
    x += "\"";
    if (comps != 1) x += " NumberOfComponents=\"" + std::to_string(comps) + "\"";
    if (tuples) x += " NumberOfTuples=\"" + std::to_string(*tuples) + "\"";
    x += " format=\"appended\" offset=\"" + std::to_string(offsets[next++]) + "\"/>\n";
  };
  auto arrays = [&](const std::vector<DataArray>& v, bool with_tuples) {
    for (const auto& a : v)
      array_tag("        ", type_name(a.values), a.name, a.components,
                with_tuples ? std::optional<size_t>(a.tuples()) : std::nullopt);
  };
  x += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt64\"";
  if (options.compress) x += " compressor=\"vtkZLibDataCompressor\"";
  x += ">\n  <PolyData>\n    <FieldData>\n";
  for (const auto& a : data.field_data)
    array_tag("      ", type_name(a.values), a.name, a.components, a.tuples());
  x += "      ";
  const size_t checksum_begin = x.size();
  x += "<DataArray type=\"UInt64\" Name=\"rj_checksum\" NumberOfTuples=\"1\" format=\"ascii\">";
  const size_t digits_at = x.size();
  x.append(kChecksumDigits, '0');
  x += "</DataArray>";
  const size_t checksum_end = x.size();
  x += "\n    </FieldData>\n";
  x += "    <Piece NumberOfPoints=\"" + std::to_string(npoints) + "\" NumberOfVerts=\"" +
       std::to_string(data.verts.size()) + "\" NumberOfLines=\"" +
       std::to_string(data.lines.size()) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
       std::to_string(data.polys.size()) + "\">\n";
  x += "      <PointData>\n";
  arrays(data.point_data, false);
  x += "      </PointData>\n      <CellData>\n";
  arrays(data.cell_data, false);
  x += "      </CellData>\n      <Points>\n";
  array_tag("        ", "Float64", "Points", 3, std::nullopt);
  x += "      </Points>\n";
  for (const char* section : {"Verts", "Lines", "Polys"}) {
    x += std::string("      <") + section + ">\n";
    array_tag("        ", "Int64", "connectivity", 1, std::nullopt);
    array_tag("        ", "Int64", "offsets", 1, std::nullopt);
    x += std::string("      </") + section + ">\n";
  }
  x += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  const std::string_view tail = "\n  </AppendedData>\n</VTKFile>\n";

  {
    std::string big;
    big.reserve(x.size() + payload + tail.size());
    advise_huge(big.data(), big.capacity());
    big += x;
    x.swap(big);
  }
  for (const EncodedBlob& e : enc) {
    x += e.header;
    if (e.raw.bytes) x.append(reinterpret_cast<const char*>(e.raw.data), e.raw.bytes);
    for (const auto& [at, n] : e.blocks)
      x.append(reinterpret_cast<const char*>(encoded.scratch->data() + at), n);
  }
  x += tail;

  const std::string_view all(x);
  uint64_t h = fnv1a(kFnvOffset, all.substr(0, checksum_begin));
  h = fnv1a(h, all.substr(checksum_end, content_end(all) - checksum_end));
  char digits[kChecksumDigits + 1];
  std::snprintf(digits, sizeof digits, "%020llu", static_cast<unsigned long long>(h));
  std::memcpy(x.data() + digits_at, digits, kChecksumDigits);

  write_file_atomic(path, x);
}

namespace {

std::string format_double(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

} // namespace

void write_pvd(const std::filesystem::path& path, const std::vector<CollectionEntry>& entries) {
  std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                  "byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& e : entries) {
    if (!std::isfinite(e.time))
      throw std::runtime_error(path.string() + ": cannot write: time of '" + e.file +
                               "' is not finite");
    if (e.file.empty())
      throw std::runtime_error(path.string() + ": cannot write: an entry has no file name");
    for (unsigned char c : e.file)
      if (c < 0x20 || c == 0x7f)
        throw std::runtime_error(path.string() + ": cannot write: file name '" + e.file +
                                 "' contains a control character");
    x += "    <DataSet timestep=\"" + format_double(e.time) + "\" part=\"0\" file=\"";
    append_escaped(x, e.file);
    x += "\"/>\n";
  }
  x += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path, x);
}

// ---------------------------------------------------------------------------------------------
// Reader

namespace {

// One line, prefixed with the file name, for every way a file can be unreadable.
struct Failure {
  std::string file;
  [[noreturn]] void operator()(const std::string& what) const {
    std::string line = file + ": " + what;
    // Names quoted from a damaged file must not break the message into several lines.
    for (char& c : line)
      if (static_cast<unsigned char>(c) < 0x20) c = '?';
    throw std::runtime_error(line);
  }
};

struct Element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attrs;
  std::string text;
  std::vector<Element> children;
  size_t begin = 0, end = 0; // byte range of the whole element in the file
  size_t content_begin = 0;  // just past the start tag

  const std::string* attr(std::string_view key) const {
    for (const auto& [k, v] : attrs)
      if (k == key) return &v;
    return nullptr;
  }
  const Element* child(std::string_view n) const {
    for (const auto& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
};

// A strict parser for the XML subset VTK writes: prolog, elements, attributes, character data,
// entity and character references, comments, CDATA and processing instructions (skipped). No
// DTDs. It stops at the '_' that opens raw appended data, since what follows is binary.
class XmlParser {
public:
  // whole: the file ends with </VTKFile>; if not, a syntax error means it was cut short.
  XmlParser(std::string_view src, const Failure& fail, bool whole)
      : s_(src), fail_(fail), whole_(whole) {}

  Element parse_document() {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") p_ = 3;
    skip_misc();
    if (at("<!DOCTYPE")) error("DOCTYPE declarations are not supported");
    if (!at("<")) error("expected the root element");
    Element root = parse_element(0);
    if (!stopped_) {
      skip_misc();
      if (p_ != s_.size()) error("content after the root element");
    }
    return root;
  }
  // Offset just past the '_' of raw appended data; npos when the file has none.
  size_t raw_start() const { return raw_start_; }

private:
  std::string_view s_;
  const Failure& fail_;
  size_t p_ = 0;
  bool whole_;
  bool stopped_ = false;
  bool vtk_root_ = false;
  size_t raw_start_ = std::string_view::npos;

  [[noreturn]] void error(const std::string& what) const {
    if (!whole_ && !vtk_root_ && p_ < s_.size()) fail_("not a VTK XML file");
    if (!whole_ || p_ >= s_.size()) fail_("truncated (the file ends inside the XML header)");
    fail_("corrupt XML at byte " + std::to_string(p_) + ": " + what);
  }
  bool at(std::string_view t) const { return s_.substr(p_, t.size()) == t; }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void skip_space() {
    while (p_ < s_.size() && is_space(s_[p_])) ++p_;
  }
  void skip_past(std::string_view end, const char* what) {
    const size_t q = s_.find(end, p_);
    if (q == std::string_view::npos) {
      p_ = s_.size();
      error(std::string("unterminated ") + what);
    }
    p_ = q + end.size();
  }
  void skip_misc() {
    for (;;) {
      skip_space();
      if (at("<?"))
        skip_past("?>", "processing instruction");
      else if (at("<!--"))
        skip_past("-->", "comment");
      else
        return;
    }
  }
  static bool name_start(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':';
  }
  static bool name_char(char c) {
    return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
  }
  std::string parse_name() {
    if (p_ >= s_.size() || !name_start(s_[p_])) error("expected a name");
    const size_t b = p_;
    while (p_ < s_.size() && name_char(s_[p_])) ++p_;
    return std::string(s_.substr(b, p_ - b));
  }
  void expect(char c) {
    if (p_ >= s_.size() || s_[p_] != c) error(std::string("expected '") + c + "'");
    ++p_;
  }
  // At '&': appends the referenced character(s).
  void parse_reference(std::string& out) {
    const size_t semi = s_.find(';', p_);
    if (semi == std::string_view::npos || semi - p_ > 12) error("bad entity reference");
    const std::string_view ref = s_.substr(p_ + 1, semi - p_ - 1);
    if (ref == "lt")
      out += '<';
    else if (ref == "gt")
      out += '>';
    else if (ref == "amp")
      out += '&';
    else if (ref == "quot")
      out += '"';
    else if (ref == "apos")
      out += '\'';
    else if (ref.size() > 1 && ref[0] == '#') {
      const bool hex = ref[1] == 'x';
      const std::string_view digits = ref.substr(hex ? 2 : 1);
      uint32_t cp = 0;
      auto [ptr, ec] =
          std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
      if (ec != std::errc() || ptr != digits.data() + digits.size() || digits.empty() || cp == 0 ||
          cp > 0x10FFFF)
        error("bad character reference");
      if (cp < 0x80)
        out += static_cast<char>(cp);
      else if (cp < 0x800) {
        out += static_cast<char>(0xC0 | (cp >> 6));
        out += static_cast<char>(0x80 | (cp & 0x3F));
      } else if (cp < 0x10000) {
        out += static_cast<char>(0xE0 | (cp >> 12));
        out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (cp & 0x3F));
      } else {
        out += static_cast<char>(0xF0 | (cp >> 18));
        out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (cp & 0x3F));
      }
    } else {
      error("unknown entity '&" + std::string(ref) + ";'");
    }
    p_ = semi + 1;
  }

  Element parse_element(int depth) {
    // VTK files nest five levels; the limit keeps hostile input from exhausting the stack.
    if (depth > 32) error("elements nested too deeply");
    Element e;
    e.begin = p_;
    expect('<');
    e.name = parse_name();
    if (depth == 0 && e.name == "VTKFile") vtk_root_ = true;
    for (;;) {
      const size_t before = p_;
      skip_space();
      if (at("/>")) {
        p_ += 2;
        e.end = p_;
        return e;
      }
      if (at(">")) {
        ++p_;
        e.content_begin = p_;
        break;
      }
      if (p_ == before) error("expected whitespace, '>' or '/>' in <" + e.name + ">");
      std::string key = parse_name();
      skip_space();
      expect('=');
      skip_space();
      if (p_ >= s_.size() || (s_[p_] != '"' && s_[p_] != '\'')) error("expected a quote");
      const char q = s_[p_++];
      std::string value;
      for (;;) {
        if (p_ >= s_.size()) error("unterminated attribute value");
        const char c = s_[p_];
        if (c == q) break;
        if (c == '<') error("'<' in an attribute value");
        if (c == '&')
          parse_reference(value);
        else {
          value += c;
          ++p_;
        }
      }
      ++p_;
      if (e.attr(key)) error("duplicate attribute '" + key + "'");
      e.attrs.emplace_back(std::move(key), std::move(value));
    }
    if (e.name == "AppendedData") {
      const std::string* enc = e.attr("encoding");
      if (enc && *enc == "raw") {
        skip_space();
        expect('_');
        raw_start_ = p_;
        stopped_ = true;
        return e;
      }
    }
    for (;;) {
      if (p_ >= s_.size()) error("unterminated <" + e.name + ">");
      if (at("</")) {
        p_ += 2;
        const std::string n = parse_name();
        if (n != e.name) error("</" + n + "> closes <" + e.name + ">");
        skip_space();
        expect('>');
        e.end = p_;
        return e;
      }
      if (at("<!--"))
        skip_past("-->", "comment");
      else if (at("<![CDATA[")) {
        p_ += 9;
        const size_t b = p_;
        skip_past("]]>", "CDATA section");
        e.text.append(s_.substr(b, p_ - 3 - b));
      } else if (at("<?"))
        skip_past("?>", "processing instruction");
      else if (at("<!"))
        error("unsupported markup declaration");
      else if (at("<")) {
        e.children.push_back(parse_element(depth + 1));
        if (stopped_) return e;
      } else if (s_[p_] == '&')
        parse_reference(e.text);
      else {
        const size_t b = p_;
        while (p_ < s_.size() && s_[p_] != '<' && s_[p_] != '&') ++p_;
        e.text.append(s_.substr(b, p_ - b));
      }
    }
  }
};

// ---- numbers in attributes

uint64_t parse_count(const Element& e, std::string_view key, const Failure& fail,
                     std::optional<uint64_t> fallback) {
  const std::string* v = e.attr(key);
  if (!v) {
    if (fallback) return *fallback;
    fail("corrupt: <" + e.name + "> has no " + std::string(key) + " attribute");
  }
  uint64_t n = 0;
  auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), n);
  if (v->empty() || ec != std::errc() || ptr != v->data() + v->size())
    fail("corrupt: <" + e.name + "> has " + std::string(key) + "=\"" + *v +
         "\", not a non-negative integer");
  return n;
}

// ---- base64, accepting '=' padding mid-stream: VTK encodes a block header and the data that
// follows it as separate base64 runs.

int b64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

bool b64_decode(std::string_view in, std::string& out) {
  out.clear();
  out.reserve(in.size() / 4 * 3);
  int quad[4];
  int n = 0, pad = 0;
  for (unsigned char c : in) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == '=') {
      if (n < 2) return false;
      ++pad;
      quad[n++] = 0;
    } else {
      if (pad) return false;
      const int v = b64_value(c);
      if (v < 0) return false;
      quad[n++] = v;
    }
    if (n == 4) {
      const uint32_t w = (uint32_t(quad[0]) << 18) | (uint32_t(quad[1]) << 12) |
                         (uint32_t(quad[2]) << 6) | uint32_t(quad[3]);
      out += static_cast<char>(w >> 16);
      if (pad < 2) out += static_cast<char>((w >> 8) & 0xFF);
      if (pad < 1) out += static_cast<char>(w & 0xFF);
      n = 0;
      pad = 0;
    }
  }
  return n == 0;
}

// ---- scalar types as they appear in files

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct ScalarInfo {
  Scalar type;
  std::string_view name;
  size_t bytes;
};
constexpr ScalarInfo kScalars[] = {
    {Scalar::Int8, "Int8", 1},       {Scalar::UInt8, "UInt8", 1},   {Scalar::Int16, "Int16", 2},
    {Scalar::UInt16, "UInt16", 2},   {Scalar::Int32, "Int32", 4},   {Scalar::UInt32, "UInt32", 4},
    {Scalar::Int64, "Int64", 8},     {Scalar::UInt64, "UInt64", 8}, {Scalar::Float32, "Float32", 4},
    {Scalar::Float64, "Float64", 8},
};

// Everything needed to turn a <DataArray> into values.
struct Source {
  std::string_view file;        // whole file
  bool compressed = false;      // vtkZLibDataCompressor
  size_t header_bytes = 8;      // UInt32 or UInt64 block headers
  bool appended_raw = false;    // <AppendedData encoding="raw">
  size_t appended_begin = 0;    // offset in file just past '_'
  size_t appended_end = 0;      // end of the appended bytes (raw) or base64 text
  std::vector<uint64_t> starts; // sorted offsets of appended arrays (base64: to bound runs)
  Failure fail;
};

uint64_t get_header_word(const unsigned char* p, size_t bytes) {
  if (bytes == 4) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

bool mul_ok(uint64_t a, uint64_t b, uint64_t& r) {
  return !__builtin_mul_overflow(a, b, &r);
}

// Decodes VTK's binary layout (see encode()) from [p, p + avail) into exactly nbytes at the
// buffer alloc() returns; alloc is called only once the headers agree with nbytes and with the
// bytes present, so a corrupt count cannot trigger a huge allocation.
template <class Alloc>
void decode_binary(const unsigned char* p, size_t avail, size_t nbytes, Alloc alloc,
                   const Source& src, const std::string& what) {
  const size_t hw = src.header_bytes;
  const auto out_of_range = [&](const std::string& detail) {
    src.fail("corrupt: " + what + ": " + detail + " (offset out of range)");
  };
  if (!src.compressed) {
    if (avail < hw) out_of_range("no room for its size header");
    const uint64_t n = get_header_word(p, hw);
    if (n != nbytes)
      src.fail("corrupt: " + what + " holds " + std::to_string(n) + " bytes, expected " +
               std::to_string(nbytes));
    if (avail - hw < n) out_of_range("its " + std::to_string(n) + " bytes run past the data");
    unsigned char* dst = alloc();
    if (n) std::memcpy(dst, p + hw, n);
    return;
  }
  if (avail < 3 * hw) out_of_range("no room for its compression header");
  const uint64_t nblocks = get_header_word(p, hw);
  const uint64_t bsize = get_header_word(p + hw, hw);
  const uint64_t last = get_header_word(p + 2 * hw, hw);
  if (nblocks > avail / hw - 3)
    out_of_range("header declares " + std::to_string(nblocks) + " blocks");
  uint64_t total = 0;
  if (nblocks > 0) {
    if (bsize == 0 || bsize > std::numeric_limits<uInt>::max() || last > bsize ||
        !mul_ok(nblocks - 1, bsize, total) ||
        __builtin_add_overflow(total, last ? last : bsize, &total))
      src.fail("corrupt: " + what + ": bad compression header");
  }
  if (total != nbytes)
    src.fail("corrupt: " + what + " holds " + std::to_string(total) + " bytes, expected " +
             std::to_string(nbytes));
  const size_t header = (3 + nblocks) * hw;
  std::vector<uint64_t> coff(nblocks + 1);
  coff[0] = header;
  for (uint64_t k = 0; k < nblocks; ++k) {
    const uint64_t c = get_header_word(p + (3 + k) * hw, hw);
    if (c > std::numeric_limits<uInt>::max())
      src.fail("corrupt: " + what + ": bad compression header");
    if (c > avail - coff[k]) out_of_range("block " + std::to_string(k) + " runs past the data");
    coff[k + 1] = coff[k] + c;
  }
  unsigned char* dst = alloc();
  std::atomic<long> bad{-1};
  const long nb = static_cast<long>(nblocks);
#pragma omp parallel if (nb > 1)
  {
    // One inflate state per thread, reset per block, instead of uncompress()'s per call.
    z_stream z{};
    const bool ready = inflateInit(&z) == Z_OK;
#pragma omp for schedule(dynamic)
    for (long k = 0; k < nb; ++k) {
      const uint64_t want = (k == nb - 1 && last) ? last : bsize;
      inflateReset(&z);
      z.next_in = const_cast<Bytef*>(p + coff[k]);
      z.avail_in = static_cast<uInt>(coff[k + 1] - coff[k]);
      z.next_out = dst + static_cast<uint64_t>(k) * bsize;
      z.avail_out = static_cast<uInt>(want);
      if (!ready || inflate(&z, Z_FINISH) != Z_STREAM_END || z.total_out != want) bad = k;
    }
    if (ready) inflateEnd(&z);
  }
  if (bad >= 0)
    src.fail("corrupt: " + what + ": zlib error in block " + std::to_string(bad.load()));
}

// The bytes an appended array's run may occupy: for base64 up to the next array's offset.
std::pair<size_t, size_t> appended_run(const Source& src, uint64_t offset,
                                       const std::string& what) {
  const uint64_t len = src.appended_end - src.appended_begin;
  if (offset > len)
    src.fail("corrupt: " + what + ": offset " + std::to_string(offset) +
             " is past the end of the appended data (offset out of range)");
  uint64_t end = len;
  if (!src.appended_raw) {
    auto it = std::upper_bound(src.starts.begin(), src.starts.end(), offset);
    if (it != src.starts.end()) end = std::min<uint64_t>(*it, len);
  }
  return {src.appended_begin + offset, src.appended_begin + end};
}

template <class Out>
bool parse_ascii_into(std::string_view text, Scalar type, std::vector<Out>& out) {
  const char* p = text.data();
  const char* e = p + text.size();
  for (;;) {
    while (p < e && (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) ++p;
    if (p == e) return true;
    if (type == Scalar::Float32 || type == Scalar::Float64) {
      if constexpr (std::is_floating_point_v<Out>) {
        // Parsed in the stored type: through double, a float could be rounded twice.
        Out v;
        if (*p == '+') ++p; // from_chars rejects a leading '+', which printf-style writers emit
        auto [q, ec] = std::from_chars(p, e, v);
        if (ec == std::errc::result_out_of_range) {
          // Denormals and overflow: strtod returns the nearest value, as the writer meant.
          const std::string tok(p, static_cast<size_t>(q - p));
          v = static_cast<Out>(std::strtod(tok.c_str(), nullptr));
        } else if (ec != std::errc()) {
          return false;
        }
        out.push_back(v);
        p = q;
      } else {
        return false;
      }
    } else {
      if constexpr (std::is_floating_point_v<Out>) {
        return false;
      } else {
        if (*p == '+') ++p;
        Out v;
        auto [q, ec] = std::from_chars(p, e, v);
        if (ec != std::errc()) return false;
        const ScalarInfo& info = kScalars[static_cast<int>(type)];
        // Range of the declared type, for values stored in a wider one.
        if (info.bytes < sizeof(Out)) {
          int64_t lo = 0, hi = 0;
          switch (type) {
          case Scalar::Int8:
            lo = -128, hi = 127;
            break;
          case Scalar::UInt8:
            lo = 0, hi = 255;
            break;
          case Scalar::Int16:
            lo = -32768, hi = 32767;
            break;
          case Scalar::UInt16:
            lo = 0, hi = 65535;
            break;
          case Scalar::Int32:
            lo = INT32_MIN, hi = INT32_MAX;
            break;
          case Scalar::UInt32:
            lo = 0, hi = UINT32_MAX;
            break;
          default:
            lo = INT64_MIN, hi = INT64_MAX;
          }
          if (static_cast<int64_t>(v) < lo || static_cast<int64_t>(v) > hi) return false;
        }
        out.push_back(v);
        p = q;
      }
    }
    if (p < e && !(*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) return false;
  }
}

template <class In, class Out> void convert(const std::string& bytes, std::vector<Out>& out) {
  const size_t n = bytes.size() / sizeof(In);
  resize_fresh(out, n);
  for (size_t i = 0; i < n; ++i) {
    In v;
    std::memcpy(&v, bytes.data() + i * sizeof(In), sizeof(In));
    out[i] = static_cast<Out>(v);
  }
}

// The stored (in-memory) type for each file type: the six of ArrayValues kept as they are, the
// other integers widened without loss.
ArrayValues make_storage(Scalar t) {
  switch (t) {
  case Scalar::Float64:
    return std::vector<double>{};
  case Scalar::Float32:
    return std::vector<float>{};
  case Scalar::UInt8:
    return std::vector<uint8_t>{};
  case Scalar::UInt64:
    return std::vector<uint64_t>{};
  case Scalar::Int64:
  case Scalar::UInt32:
    return std::vector<int64_t>{};
  default:
    return std::vector<int32_t>{};
  }
}

// Reads the values of a <DataArray>: count is the number of scalars the file structure implies.
ArrayValues read_values(const Element& e, uint64_t count, const Source& src,
                        const std::string& what) {
  const std::string* type = e.attr("type");
  if (!type) src.fail("corrupt: " + what + " has no type attribute");
  const ScalarInfo* info = nullptr;
  for (const auto& s : kScalars)
    if (s.name == *type) info = &s;
  if (!info) src.fail("unsupported: " + what + " has type " + *type + " (only numeric arrays)");
  const std::string* format = e.attr("format");
  if (!format) src.fail("corrupt: " + what + " has no format attribute");
  ArrayValues values = make_storage(info->type);

  if (*format == "ascii") {
    bool ok = std::visit(
        [&](auto& vec) {
          vec.reserve(std::min<uint64_t>(count, e.text.size() / 2 + 1));
          return parse_ascii_into(e.text, info->type, vec);
        },
        values);
    if (!ok) src.fail("corrupt: " + what + ": unreadable ascii value for type " + *type);
    const size_t got = std::visit([](const auto& v) { return v.size(); }, values);
    if (got != count)
      src.fail("corrupt: " + what + " has " + std::to_string(got) + " values, expected " +
               std::to_string(count));
    return values;
  }

  uint64_t nbytes = 0;
  if (!mul_ok(count, info->bytes, nbytes))
    src.fail("corrupt: " + what + ": " + std::to_string(count) + " values is too many");
  std::string decoded; // base64 runs
  const unsigned char* p = nullptr;
  size_t avail = 0;
  if (*format == "binary") {
    if (!b64_decode(e.text, decoded)) src.fail("corrupt: " + what + ": bad base64 data");
    p = reinterpret_cast<const unsigned char*>(decoded.data());
    avail = decoded.size();
  } else if (*format == "appended") {
    if (src.appended_begin == 0)
      src.fail("corrupt: " + what + " refers to appended data, but the file has none");
    const uint64_t offset = parse_count(e, "offset", src.fail, std::nullopt);
    auto [b, end] = appended_run(src, offset, what);
    if (src.appended_raw) {
      p = reinterpret_cast<const unsigned char*>(src.file.data()) + b;
      avail = end - b;
    } else {
      if (!b64_decode(src.file.substr(b, end - b), decoded))
        src.fail("corrupt: " + what + ": bad base64 data");
      p = reinterpret_cast<const unsigned char*>(decoded.data());
      avail = decoded.size();
    }
  } else {
    src.fail("unsupported: " + what + " has format \"" + *format + "\"");
  }
  const bool same = std::visit(
      [&](auto& vec) {
        using T = typename std::decay_t<decltype(vec)>::value_type;
        return sizeof(T) == info->bytes && info->type != Scalar::UInt32;
      },
      values);
  if (same) {
    std::visit(
        [&](auto& vec) {
          const auto alloc = [&] {
            resize_fresh(vec, count);
            return reinterpret_cast<unsigned char*>(vec.data());
          };
          decode_binary(p, avail, nbytes, alloc, src, what);
        },
        values);
    return values;
  }
  std::string bytes;
  const auto alloc = [&] {
    resize_fresh(bytes, nbytes);
    return reinterpret_cast<unsigned char*>(bytes.data());
  };
  decode_binary(p, avail, nbytes, alloc, src, what);
  std::visit(
      [&](auto& vec) {
        switch (info->type) {
        case Scalar::Int8:
          convert<int8_t>(bytes, vec);
          break;
        case Scalar::Int16:
          convert<int16_t>(bytes, vec);
          break;
        case Scalar::UInt16:
          convert<uint16_t>(bytes, vec);
          break;
        case Scalar::UInt32:
          convert<uint32_t>(bytes, vec);
          break;
        default:
          break; // same-size types took the direct path
        }
      },
      values);
  return values;
}

template <class Out>
std::vector<Out> to_vector(ArrayValues&& v, const Source& src, const std::string& what) {
  return std::visit(
      [&](auto&& vec) -> std::vector<Out> {
        using T = typename std::decay_t<decltype(vec)>::value_type;
        if constexpr (std::is_same_v<T, Out>) {
          return std::move(vec);
        } else {
          std::vector<Out> out(vec.size());
          for (size_t i = 0; i < vec.size(); ++i) {
            if constexpr (std::is_integral_v<Out>) {
              if constexpr (std::is_floating_point_v<T>) {
                src.fail("corrupt: " + what + " holds floating-point values");
              } else if constexpr (std::is_same_v<T, uint64_t>) {
                if (vec[i] > static_cast<uint64_t>(INT64_MAX))
                  src.fail("corrupt: " + what + " holds a value out of range");
              }
            }
            out[i] = static_cast<Out>(vec[i]);
          }
          return out;
        }
      },
      std::move(v));
}

const Element* data_array(const Element& parent, std::string_view name) {
  for (const auto& c : parent.children)
    if (c.name == "DataArray") {
      const std::string* n = c.attr("Name");
      if (name.empty() || (n && *n == name)) return &c;
    }
  return nullptr;
}

DataArray read_array(const Element& c, std::optional<uint64_t> tuples, const char* section,
                     const Source& src) {
  const std::string* n = c.attr("Name");
  DataArray a;
  a.name = n ? *n : "";
  const std::string what = std::string(section) + " array '" + a.name + "'";
  const uint64_t comps = parse_count(c, "NumberOfComponents", src.fail, 1);
  if (comps < 1 || comps > 1000000)
    src.fail("corrupt: " + what + " has " + std::to_string(comps) + " components");
  a.components = static_cast<int>(comps);
  const uint64_t nt = tuples ? *tuples : parse_count(c, "NumberOfTuples", src.fail, std::nullopt);
  uint64_t count;
  if (!mul_ok(nt, comps, count)) src.fail("corrupt: " + what + ": too many values");
  a.values = read_values(c, count, src, what);
  return a;
}

std::vector<DataArray> read_arrays(const Element* parent, std::optional<uint64_t> tuples,
                                   const char* section, const Source& src) {
  std::vector<DataArray> out;
  if (!parent) return out;
  for (const auto& c : parent->children)
    if (c.name == "DataArray") out.push_back(read_array(c, tuples, section, src));
  return out;
}

void collect_offsets(const Element& e, Source& src) {
  for (const auto& c : e.children) {
    if (c.name == "DataArray") {
      const std::string* f = c.attr("format");
      if (f && *f == "appended")
        src.starts.push_back(parse_count(c, "offset", src.fail, std::nullopt));
    }
    collect_offsets(c, src);
  }
}

CellArray read_cells(const Element& piece, const char* section, uint64_t ncells, uint64_t npoints,
                     const Source& src) {
  CellArray cells;
  const Element* e = piece.child(section);
  if (!e) {
    if (ncells)
      src.fail(std::string("corrupt: no <") + section + "> for its " + std::to_string(ncells) +
               " cells");
    return cells;
  }
  const std::string where = std::string(section) + " ";
  const Element* off = data_array(*e, "offsets");
  const Element* con = data_array(*e, "connectivity");
  if (!off || !con) {
    if (ncells) src.fail(std::string("corrupt: <") + section + "> lacks connectivity or offsets");
    return cells;
  }
  cells.offsets =
      to_vector<int64_t>(read_values(*off, ncells, src, where + "offsets"), src, where + "offsets");
  int64_t prev = 0;
  for (size_t i = 0; i < cells.offsets.size(); ++i) {
    if (cells.offsets[i] < prev)
      src.fail("corrupt: " + where + "offsets decrease at cell " + std::to_string(i));
    prev = cells.offsets[i];
  }
  cells.connectivity = to_vector<int64_t>(
      read_values(*con, static_cast<uint64_t>(prev), src, where + "connectivity"), src,
      where + "connectivity");
  for (size_t i = 0; i < cells.connectivity.size(); ++i)
    if (cells.connectivity[i] < 0 || static_cast<uint64_t>(cells.connectivity[i]) >= npoints)
      src.fail("corrupt: " + where + "connectivity entry " + std::to_string(i) + " is point " +
               std::to_string(cells.connectivity[i]) + ", but there are " +
               std::to_string(npoints) + " points");
  return cells;
}

struct VtkDocument {
  Element root;
  size_t raw_start; // just past the '_' of raw appended data, or npos
  size_t end;       // content_end()
};

// The whole file, in huge pages (see Buffer); the messages are read_file()'s.
Buffer load(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(name + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(name + ": is a directory, expected a file");
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(name + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size < 0) {
    ::close(fd);
    throw std::runtime_error(name + ": cannot open: " + std::strerror(errno));
  }
  Buffer b(static_cast<size_t>(st.st_size));
  size_t got = 0;
  while (got < b.size()) {
    const ssize_t r = ::read(fd, b.data() + got, b.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      const int err = errno;
      ::close(fd);
      // The file shrank while being read: the writer was not atomic.
      if (r == 0) throw std::runtime_error(name + ": truncated (shrank while being read)");
      throw std::runtime_error(name + ": cannot read: " + std::strerror(err));
    }
    got += static_cast<size_t>(r);
  }
  ::close(fd);
  return b;
}

// Checks the parts every VTK XML reader needs.
VtkDocument parse_vtk(std::string_view bytes, const Failure& fail, std::string_view want) {
  if (bytes.empty()) fail("empty file");
  size_t i = bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < bytes.size() && is_ws(bytes[i])) ++i;
  if (i == bytes.size() || bytes[i] != '<' ||
      (i + 1 < bytes.size() && !(bytes[i + 1] == '?' || bytes[i + 1] == '!' ||
                                 std::isalpha(static_cast<unsigned char>(bytes[i + 1])))))
    fail("not a VTK XML file");
  const size_t end = content_end(bytes);
  constexpr std::string_view close = "</VTKFile>";
  // Raw appended data stops the parser at '_', so only the end says whether the file is whole.
  const bool whole = end >= close.size() && bytes.substr(end - close.size(), close.size()) == close;
  XmlParser parser(bytes, fail, whole);
  Element root = parser.parse_document();
  if (root.name != "VTKFile") fail("not a VTK XML file (root element <" + root.name + ">)");
  const std::string* type = root.attr("type");
  if (!type) fail("not a VTK XML file (<VTKFile> has no type)");
  if (*type != want) fail("is a " + *type + " file, expected " + std::string(want));
  if (!whole) fail("truncated (the file ends before </VTKFile>)");
  const std::string* order = root.attr("byte_order");
  if (order && *order != "LittleEndian")
    fail("unsupported: byte_order " + *order + " (only LittleEndian)");
  return {std::move(root), parser.raw_start(), end};
}

} // namespace

PolyData read_vtp(const std::filesystem::path& path) {
  const Buffer file = load(path);
  const std::string_view bytes(reinterpret_cast<const char*>(file.data()), file.size());
  const Failure fail{path.string()};
  const VtkDocument doc = parse_vtk(bytes, fail, "PolyData");
  const Element& root = doc.root;

  Source src;
  src.file = bytes;
  src.fail = fail;
  if (const std::string* ht = root.attr("header_type")) {
    if (*ht == "UInt32")
      src.header_bytes = 4;
    else if (*ht == "UInt64")
      src.header_bytes = 8;
    else
      fail("unsupported: header_type " + *ht);
  } else {
    src.header_bytes = 4; // the version 0.1 layout
  }
  if (const std::string* c = root.attr("compressor"); c && !c->empty()) {
    if (*c != "vtkZLibDataCompressor")
      fail("unsupported: compressor " + *c + " (only vtkZLibDataCompressor)");
    src.compressed = true;
  }

  const Element* poly = root.child("PolyData");
  if (!poly) fail("corrupt: no <PolyData> element");
  const Element* field = poly->child("FieldData");

  // The checksum covers every byte of the file except its own element.
  if (const Element* sum = field ? data_array(*field, kChecksumName) : nullptr) {
    std::vector<uint64_t> v;
    const std::string* t = sum->attr("type");
    if (!t || *t != "UInt64" || !parse_ascii_into(sum->text, Scalar::UInt64, v) || v.size() != 1)
      fail("corrupt: unreadable rj_checksum");
    const std::string_view all(bytes);
    uint64_t h = fnv1a(kFnvOffset, all.substr(0, sum->begin));
    h = fnv1a(h, all.substr(sum->end, doc.end - sum->end));
    if (h != v[0]) fail("corrupt (checksum mismatch: the file was damaged after writing)");
  }

  if (const Element* app = root.child("AppendedData")) {
    const std::string* enc = app->attr("encoding");
    if (!enc || (*enc != "raw" && *enc != "base64"))
      fail("unsupported: AppendedData encoding " + (enc ? *enc : std::string("(none)")));
    if (*enc == "raw") {
      src.appended_raw = true;
      src.appended_begin = doc.raw_start;
      const size_t close = bytes.rfind("</AppendedData>");
      if (close == std::string::npos || close < src.appended_begin)
        fail("truncated (no </AppendedData>)");
      src.appended_end = close;
    } else {
      const size_t us = app->text.find('_');
      if (us == std::string::npos) fail("corrupt: <AppendedData> lacks its '_' marker");
      // Base64 text has no entities, so text positions map to file positions directly.
      src.appended_begin = app->content_begin + us + 1;
      src.appended_end = app->content_begin + app->text.size();
    }
  }

  const Element* piece = nullptr;
  size_t npieces = 0;
  for (const auto& c : poly->children)
    if (c.name == "Piece") {
      ++npieces;
      if (!piece) piece = &c;
    }
  if (!piece) fail("corrupt: no <Piece> element");
  if (npieces > 1)
    fail("unsupported: " + std::to_string(npieces) + " pieces (only single-piece files)");

  // Offsets of appended arrays, to bound each base64 run.
  collect_offsets(*poly, src);
  std::sort(src.starts.begin(), src.starts.end());

  const uint64_t npoints = parse_count(*piece, "NumberOfPoints", fail, 0);
  const uint64_t nverts = parse_count(*piece, "NumberOfVerts", fail, 0);
  const uint64_t nlines = parse_count(*piece, "NumberOfLines", fail, 0);
  const uint64_t nstrips = parse_count(*piece, "NumberOfStrips", fail, 0);
  const uint64_t npolys = parse_count(*piece, "NumberOfPolys", fail, 0);
  if (nstrips) fail("unsupported: triangle strips (" + std::to_string(nstrips) + ")");

  PolyData out;
  if (npoints) {
    const Element* pts = piece->child("Points");
    const Element* arr = pts ? data_array(*pts, "") : nullptr;
    if (!arr) fail("corrupt: no <Points> for its " + std::to_string(npoints) + " points");
    if (parse_count(*arr, "NumberOfComponents", fail, 1) != 3)
      fail("corrupt: points do not have 3 components");
    uint64_t n;
    if (!mul_ok(npoints, 3, n)) fail("corrupt: too many points");
    ArrayValues v = read_values(*arr, n, src, "points");
    if (std::holds_alternative<std::vector<double>>(v))
      out.points = std::move(std::get<std::vector<double>>(v));
    else if (std::holds_alternative<std::vector<float>>(v))
      out.points = to_vector<double>(std::move(v), src, "points");
    else
      fail("unsupported: points are not Float32 or Float64");
  }
  out.verts = read_cells(*piece, "Verts", nverts, npoints, src);
  out.lines = read_cells(*piece, "Lines", nlines, npoints, src);
  out.polys = read_cells(*piece, "Polys", npolys, npoints, src);
  out.point_data = read_arrays(piece->child("PointData"), npoints, "point", src);
  out.cell_data = read_arrays(piece->child("CellData"), nverts + nlines + npolys, "cell", src);
  if (field) {
    for (const auto& c : field->children) {
      if (c.name != "DataArray") continue;
      const std::string* n = c.attr("Name");
      if (n && *n == kChecksumName) continue;
      out.field_data.push_back(read_array(c, std::nullopt, "field", src));
    }
  }
  return out;
}

std::vector<CollectionEntry> read_pvd(const std::filesystem::path& path) {
  const Buffer file = load(path);
  const std::string_view bytes(reinterpret_cast<const char*>(file.data()), file.size());
  const Failure fail{path.string()};
  const VtkDocument doc = parse_vtk(bytes, fail, "Collection");
  const Element& root = doc.root;
  const Element* coll = root.child("Collection");
  if (!coll) fail("corrupt: no <Collection> element");
  std::vector<CollectionEntry> out;
  for (const auto& c : coll->children) {
    if (c.name != "DataSet") continue;
    const std::string* t = c.attr("timestep");
    const std::string* f = c.attr("file");
    if (!f) fail("corrupt: a <DataSet> has no file attribute");
    CollectionEntry e{0.0, *f};
    if (t) {
      auto [ptr, ec] = std::from_chars(t->data(), t->data() + t->size(), e.time);
      if (ec != std::errc() || ptr != t->data() + t->size())
        fail("corrupt: timestep \"" + *t + "\" is not a number");
    }
    out.push_back(std::move(e));
  }
  return out;
}

} // namespace rj::vtk
