// The same surface in every format imports to the same metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "surface/export.hpp"
#include "surface/import.hpp"
#include "surface/surface_job.hpp"
#include "surface/synthetic.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double deg = std::numbers::pi / 180;
constexpr double mm = 1e-3;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("rj_surface_formats_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The surface as a scanner would save it: millimetres, not centred, tilted.
rj::TriangleMesh as_scanned(rj::TriangleMesh m,
                            const Eigen::Vector3d& axis = Eigen::Vector3d(1, 1, 0).normalized()) {
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(12 * deg, axis).toRotationMatrix();
  for (auto& p : m.vertices) p = tilt * (p / mm) + Eigen::Vector3d(100, 50, 20);
  return m;
}

rj::TriangleMesh fractal() {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::fractal;
  s.length = 20 * mm;
  s.width = 12 * mm;
  s.resolution = 0.5 * mm;
  s.hurst = 0.7;
  s.rms = 0.5 * mm;
  s.seed = 21;
  return rj::make_synthetic_surface(s);
}

rj::SyntheticSpec sawtooth_spec() {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = 20 * mm;
  s.width = 10 * mm;
  s.resolution = 0.5 * mm;
  s.angle = 25 * deg;
  s.wavelength = 5 * mm;
  return s;
}

rj::SurfaceResult measure(const fs::path& file) {
  rj::SurfaceJob job;
  job.input = file;
  job.scale = 1e-3;
  return rj::run_surface_job(job, [](const std::string&) {});
}

// assimp keeps coordinates in single precision (ai_real is float in Debian's build), as do
// STL and glTF themselves: 6e-8 relative on coordinates around 100 mm, i.e. ~1e-5 mm, which
// moves slopes over 0.5 mm sampling by ~2e-5.
constexpr double float_slope = 5e-5;
// assimp's 3MF exporter prints 6 significant digits: 1e-4 mm on coordinates around 100 mm,
// up to 4e-4 on the slope of a 0.5 mm edge.
constexpr double six_digit_slope = 5e-4;

void expect_same(const rj::SurfaceResult& a, const rj::SurfaceResult& b, double slope_tol,
                 const std::string& what, bool same_triangles = true) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.metrics.vertices, b.metrics.vertices);
  if (same_triangles) {
    EXPECT_EQ(a.metrics.triangles, b.metrics.triangles);
  }
  EXPECT_NEAR(a.metrics.area_m2, b.metrics.area_m2, slope_tol * b.metrics.area_m2);
  EXPECT_NEAR(a.metrics.profiles.z2_x, b.metrics.profiles.z2_x, slope_tol);
  EXPECT_NEAR(a.metrics.profiles.z2_y, b.metrics.profiles.z2_y, slope_tol);
  EXPECT_NEAR(a.metrics.profiles.rq_m, b.metrics.profiles.rq_m, slope_tol * 1e-3);
  // The coordinate quantum is the slope tolerance times the 0.5 mm edge (≈ 100 mm × precision).
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(a.metrics.extent_m[k], b.metrics.extent_m[k], slope_tol * 0.5e-3);
  ASSERT_EQ(a.metrics.directional.size(), b.metrics.directional.size());
  for (size_t k = 0; k < a.metrics.directional.size(); ++k) {
    EXPECT_NEAR(a.metrics.directional[k].theta_max, b.metrics.directional[k].theta_max, slope_tol);
    EXPECT_NEAR(a.metrics.directional[k].a0, b.metrics.directional[k].a0, slope_tol);
  }
}

TEST(SurfaceFormats, EveryWrittenFormatImportsToTheSameMetrics) {
  TempDir dir;
  const rj::TriangleMesh scanned = as_scanned(fractal());
  // The reference keeps double precision: .vtp is read without assimp.
  rj::write_mesh(scanned, dir.path / "reference.vtp");
  const rj::SurfaceResult reference = measure(dir.path / "reference.vtp");
  EXPECT_LT(reference.transform.rotation(2, 2), std::cos(5 * deg)); // the tilt was undone

  struct Case {
    rj::MeshFormat format;
    const char* file;
    double tol;
  };
  const Case cases[] = {
      {rj::MeshFormat::ply_ascii, "a.ply", float_slope},
      {rj::MeshFormat::stl, "s.stl", float_slope},
      {rj::MeshFormat::stl_ascii, "a.stl", float_slope},
      {rj::MeshFormat::ply, "b.ply", float_slope},
      {rj::MeshFormat::obj, "s.obj", float_slope},
      {rj::MeshFormat::off, "s.off", float_slope},
      {rj::MeshFormat::gltf, "s.gltf", float_slope},
      {rj::MeshFormat::glb, "s.glb", float_slope},
      {rj::MeshFormat::threemf, "s.3mf", six_digit_slope},
  };
  for (const Case& c : cases) {
    const fs::path file = dir.path / c.file;
    rj::write_mesh(scanned, file, c.format);
    expect_same(measure(file), reference, c.tol, rj::mesh_format_name(c.format));
  }
}

// A rough, tilted scan as a bare point cloud: its rim zig-zags in plan, and the Delaunay
// triangles bridging the notches must be peeled off, leaving the grid's own triangle count.
TEST(SurfaceFormats, TiltedRoughPointCloudTriangulatesLikeTheMesh) {
  TempDir dir;
  const rj::TriangleMesh scanned = as_scanned(fractal());
  rj::write_mesh(scanned, dir.path / "reference.vtp");
  rj::write_mesh(scanned, dir.path / "points.ply", rj::MeshFormat::ply_points);
  const rj::SurfaceResult reference = measure(dir.path / "reference.vtp");
  const rj::SurfaceResult cloud = measure(dir.path / "points.ply");
  EXPECT_EQ(cloud.metrics.triangles, scanned.triangle_count());
  EXPECT_EQ(cloud.metrics.vertices, scanned.vertex_count());
  // Delaunay splits each (non-planar) grid square along either diagonal, which changes the
  // surface inside the square: 0.3% on Z2 and 0.01% on the area for this one, against 5% on Z2
  // when the rim's bridging triangles were left in (the profiles along the rim cross them).
  const auto& a = cloud.metrics;
  const auto& b = reference.metrics;
  EXPECT_NEAR(a.profiles.z2_x / b.profiles.z2_x, 1.0, 0.01);
  EXPECT_NEAR(a.profiles.z2_y / b.profiles.z2_y, 1.0, 0.01);
  EXPECT_NEAR(a.profiles.rq_m / b.profiles.rq_m, 1.0, 0.01);
  EXPECT_NEAR(a.area_m2 / b.area_m2, 1.0, 1e-3);
}

TEST(SurfaceFormats, VtpRoundTripIsExact) {
  TempDir dir;
  const rj::TriangleMesh m = fractal();
  rj::write_mesh(m, dir.path / "joint.vtp");
  const rj::TriangleMesh back = rj::load_surface(dir.path / "joint.vtp");
  ASSERT_EQ(back.vertices.size(), m.vertices.size());
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  for (size_t k = 0; k < m.vertices.size(); ++k) EXPECT_EQ(back.vertices[k], m.vertices[k]);
  for (size_t k = 0; k < m.triangles.size(); ++k) EXPECT_EQ(back.triangles[k], m.triangles[k]);
}

// Two nodes instancing one mesh, one translated and one turned about z: the import merges both
// with their transforms.
TEST(SurfaceFormats, MeshesAreMergedWithTheirNodeTransforms) {
  TempDir dir;
  rj::SyntheticSpec s = sawtooth_spec();
  const rj::TriangleMesh m = rj::make_synthetic_surface(s);
  rj::write_mesh(m, dir.path / "one.gltf");
  nlohmann::json doc = nlohmann::json::parse(rj::read_file(dir.path / "one.gltf"));
  const double half = std::sqrt(0.5);
  doc["nodes"] = {{{"mesh", 0}, {"translation", {0.5, 0.0, 0.0}}},
                  {{"mesh", 0}, {"rotation", {0.0, 0.0, half, half}}}}; // 90° about z
  doc["scenes"][0]["nodes"] = {0, 1};
  rj::write_file_atomic(dir.path / "two.gltf", doc.dump());
  const rj::ImportedMesh imported = rj::import_mesh(dir.path / "two.gltf");
  EXPECT_EQ(imported.meshes, 2u);
  ASSERT_EQ(imported.mesh.triangle_count(), 2 * m.triangle_count());
  const rj::Bounds b = imported.mesh.bounds();
  // The turned copy spans x in [−W/2, W/2] and y in [−L/2, L/2]; the moved one x up to 0.5 + L/2.
  EXPECT_NEAR(b.min.x(), -s.width / 2, 1e-7);
  EXPECT_NEAR(b.max.x(), 0.5 + s.length / 2, 1e-7);
  EXPECT_NEAR(b.min.y(), -s.length / 2, 1e-7);
  EXPECT_NEAR(b.max.y(), s.length / 2, 1e-7);
  // Single precision 0.5 m from the origin: 3e-8 m on 0.5 mm edges.
  EXPECT_NEAR(imported.mesh.total_area(), 2 * m.total_area(), float_slope * m.total_area());
}

std::string binary_stl_with_solid_header(const rj::TriangleMesh& m) {
  std::string out = "solid but binary";
  out.resize(80, ' ');
  auto put = [&](auto v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(static_cast<uint32_t>(m.triangle_count()));
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) put(0.0f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put(static_cast<float>(m.corner(t, c)[k]));
    put(static_cast<uint16_t>(0));
  }
  return out;
}

// The sawtooth's grid squares lie within one flank, so quads, colours and a bare point cloud
// all describe exactly the same surface.
TEST(SurfaceFormats, QuadsColoursSolidHeaderAndPointCloudsToo) {
  TempDir dir;
  const rj::SyntheticSpec spec = sawtooth_spec();
  // Tilted about y, so that the file's +x seen on the mean plane is the sawtooth's x.
  const rj::TriangleMesh scanned =
      as_scanned(rj::make_synthetic_surface(spec), Eigen::Vector3d::UnitY());
  rj::write_mesh(scanned, dir.path / "reference.vtp");
  const rj::SurfaceResult reference = measure(dir.path / "reference.vtp");
  EXPECT_NEAR(reference.metrics.profiles.z2_x, std::tan(spec.angle), 1e-9);

  rj::write_file_atomic(dir.path / "solid.stl", binary_stl_with_solid_header(scanned));
  expect_same(measure(dir.path / "solid.stl"), reference, float_slope, "binary STL 'solid'");

  // Quads: the synthetic grid's vertices are numbered column by column (ny per column).
  const size_t ny = static_cast<size_t>(std::llround(spec.width / spec.resolution)) + 1;
  const size_t nx = scanned.vertex_count() / ny;
  {
    std::ostringstream obj;
    obj.precision(17);
    for (const auto& p : scanned.vertices)
      obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (size_t i = 0; i + 1 < nx; ++i)
      for (size_t j = 0; j + 1 < ny; ++j) {
        const size_t a = i * ny + j + 1, b = (i + 1) * ny + j + 1;
        obj << "f " << a << ' ' << b << ' ' << b + 1 << ' ' << a + 1 << '\n';
      }
    rj::write_file_atomic(dir.path / "quads.obj", obj.str());
    expect_same(measure(dir.path / "quads.obj"), reference, float_slope, "OBJ quads");
  }
  {
    // Binary PLY with float coordinates and per-vertex colours.
    std::ostringstream head;
    head << "ply\nformat binary_little_endian 1.0\nelement vertex " << scanned.vertex_count()
         << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
            "property uchar green\nproperty uchar blue\nelement face "
         << scanned.triangle_count() << "\nproperty list uchar uint vertex_indices\nend_header\n";
    std::string bytes = head.str();
    auto put = [&](auto v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
    for (const auto& p : scanned.vertices) {
      for (int k = 0; k < 3; ++k) put(static_cast<float>(p[k]));
      put(uint8_t{200}), put(uint8_t{150}), put(uint8_t{90});
    }
    for (const auto& t : scanned.triangles) {
      put(uint8_t{3});
      for (uint32_t v : t) put(v);
    }
    rj::write_file_atomic(dir.path / "colour.ply", bytes);
    expect_same(measure(dir.path / "colour.ply"), reference, float_slope, "PLY with colours");
  }
  {
    // A photogrammetry point cloud: positions, normals and colours, no faces.
    std::ostringstream ply;
    ply.precision(17);
    ply << "ply\nformat ascii 1.0\nelement vertex " << scanned.vertex_count()
        << "\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\n"
           "property float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\n"
           "property uchar blue\nend_header\n";
    for (const auto& p : scanned.vertices)
      ply << p.x() << ' ' << p.y() << ' ' << p.z() << " 0 0 1 120 110 100\n";
    rj::write_file_atomic(dir.path / "points.ply", ply.str());
    const rj::ImportedMesh imported = rj::import_mesh(dir.path / "points.ply");
    EXPECT_EQ(imported.point_cloud_points, scanned.vertex_count());
    // Delaunay may split each (cocircular) grid square along either diagonal: same count.
    EXPECT_EQ(imported.mesh.triangle_count(), scanned.triangle_count());
    expect_same(measure(dir.path / "points.ply"), reference, float_slope, "point-only PLY");
  }
}

// Broken PLY headers are refused in one line before assimp reads them (assimp 5.2 loops forever
// on a header without end_header; found by fuzzing), whatever the extension, since assimp also
// recognises PLY by its content.
TEST(SurfaceFormats, BrokenPlyHeadersAreRefusedInOneLine) {
  TempDir dir;
  const std::string vertices = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const auto message = [&](const std::string& name, const std::string& text) -> std::string {
    rj::write_file_atomic(dir.path / name, text);
    try {
      rj::import_mesh(dir.path / name);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message("good.ply", vertices + faces + "end_header\n" + body), "");
  const std::string file = (dir.path / "no-end.ply").string();
  EXPECT_EQ(message("no-end.ply", vertices + faces + "end_heade\n" + body),
            file + ": malformed PLY header: line 9: unknown keyword 'end_heade'");
  EXPECT_EQ(message("no-end.ply", vertices + faces + body),
            file + ": malformed PLY header: line 9: unknown keyword '0'");
  EXPECT_EQ(message("no-end.ply", vertices + "element facey\n" + body),
            file + ": malformed PLY header: line 7: not 'element NAME COUNT'");
  EXPECT_EQ(message("no-end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
            file + ": malformed PLY header: no end_header line");
  EXPECT_EQ(message("no-end.ply", "ply\nelement vertex 3\nend_header\n"),
            file + ": malformed PLY header: line 2: 'element' before the format line");
  // A count the file cannot hold: assimp would size its arrays by it first.
  EXPECT_EQ(
      message("no-end.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                            "property float x\nend_header\n0123"),
      file + ": malformed PLY header: element 'vertex' counts 4000000000 but the file holds 4 "
             "bytes after the header");
  EXPECT_EQ(message("ply-content.stl", vertices + faces + body),
            (dir.path / "ply-content.stl").string() +
                ": malformed PLY header: line 9: unknown keyword '0'");
}

// A file on which assimp itself aborts (an OFF whose faces run into zero bytes: an assertion in
// its triangulation; found by fuzzing) is an error line, not the end of the tool: assimp runs
// in a child process.
TEST(SurfaceFormats, AFileThatAbortsTheMeshReaderIsAnErrorLine) {
  TempDir dir;
  std::string off = "OFF\n9 8 0\n";
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) off += std::to_string(x) + " " + std::to_string(y) + " 0.1\n";
  off += "3 0 1 4";
  off += std::string(200, '\0');
  rj::write_file_atomic(dir.path / "broken.off", off);
  try {
    rj::import_mesh(dir.path / "broken.off");
    FAIL() << "imported";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((dir.path / "broken.off").string() +
                          ": cannot read as a mesh (stopped by signal 6 (Aborted)",
                      0),
              0u)
        << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

} // namespace
