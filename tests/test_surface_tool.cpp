// rj-import end to end: the report, the warnings, and one clear error per bad input.
#include <algorithm>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "io/atomic_file.hpp"
#include "surface/export.hpp"
#include "surface/import.hpp"
#include "surface/synthetic.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double deg = std::numbers::pi / 180;

struct ToolRun {
  int code;
  std::string err;
};

class ImportTool : public ::testing::Test {
protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("rj_import_tool_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  ToolRun run(const std::string& args) {
    const fs::path err = dir / "stderr.txt";
    const std::string cmd = "cd '" + dir.string() + "' && " RJ_BIN_DIR "/rj-import " + args +
                            " > /dev/null 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, rj::read_file(err)};
  }
  nlohmann::json report(const std::string& name = "r.json") {
    return nlohmann::json::parse(rj::read_file(dir / name));
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
  }
};

rj::TriangleMesh sawtooth_mm(double tilt_about_y) {
  rj::SyntheticSpec s;
  s.kind = rj::SyntheticKind::sawtooth;
  s.length = 40e-3;
  s.width = 20e-3;
  s.resolution = 0.5e-3;
  s.angle = 20 * deg;
  s.wavelength = 10e-3;
  rj::TriangleMesh m = rj::make_synthetic_surface(s);
  const Eigen::Matrix3d q =
      Eigen::AngleAxisd(tilt_about_y, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto& p : m.vertices) p = q * (p * 1e3) + Eigen::Vector3d(250, -40, 12);
  return m;
}

TEST_F(ImportTool, SyntheticSawtoothReport) {
  const ToolRun r = run("--synthetic sawtooth --angle 20deg --wavelength 10mm --size 40mm,20mm "
                        "--resolution 0.5mm -o saw.vtp --report r.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = report();
  for (const char* key :
       {"triangles", "vertices", "area_m2", "extent_m", "transform", "sampling_interval_m", "z2_x",
        "z2_y", "jrc_x", "jrc_y", "rq_m", "directional"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["triangles"], 6400);
  EXPECT_EQ(j["vertices"], 81 * 41);
  EXPECT_NEAR(j["z2_x"].get<double>(), std::tan(20 * deg), 1e-12);
  EXPECT_NEAR(j["z2_y"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["jrc_x"].get<double>(), 32.2 + 32.47 * std::log10(std::tan(20 * deg)), 1e-9);
  EXPECT_EQ(j["jrc_y"], 0.0);
  EXPECT_EQ(j["jrc_y_in_range"], false);
  EXPECT_EQ(j["sampling_interval_m"], 0.5e-3);
  EXPECT_NEAR(j["area_m2"].get<double>(), 40e-3 * 20e-3 / std::cos(20 * deg), 1e-12);
  EXPECT_NEAR(j["extent_m"][0].get<double>(), 0.04, 1e-15);
  EXPECT_NEAR(j["extent_m"][1].get<double>(), 0.02, 1e-15);
  ASSERT_EQ(j["directional"].size(), 24u);
  for (size_t k = 0; k < 24; ++k) {
    const auto& d = j["directional"][k];
    EXPECT_NEAR(d["azimuth_deg"].get<double>(), 15.0 * static_cast<double>(k), 1e-9);
    for (const char* key : {"A0", "theta_max_deg", "C", "theta_max_over_c_plus_1"})
      EXPECT_TRUE(d.contains(key)) << key;
  }
  EXPECT_NEAR(j["directional"][0]["theta_max_deg"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(j["directional"][0]["A0"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["directional"][0]["theta_max_over_c_plus_1"].get<double>(), 20.0, 1e-6);
  EXPECT_EQ(j["directional"][6]["theta_max_deg"], 0.0); // 90°: along the ridges
  const rj::TriangleMesh back = rj::load_surface(dir / "saw.vtp");
  EXPECT_EQ(back.triangle_count(), 6400u);
}

TEST_F(ImportTool, TiltedScanIsLevelledAndTheTransformUndoesTheTilt) {
  rj::write_mesh(sawtooth_mm(15 * deg), dir / "scan.stl");
  const ToolRun r = run("scan.stl -o joint.ply --report r.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("assuming the file is in millimetres"), std::string::npos) << r.err;
  const nlohmann::json j = report();
  Eigen::Matrix3d rotation;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) rotation(a, b) = j["transform"]["rotation"][a][b];
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(15 * deg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((rotation * tilt - Eigen::Matrix3d::Identity()).norm(), 1e-6);
  EXPECT_EQ(j["transform"]["scale"], 1e-3);
  // Single-precision STL: slopes to ~1e-5.
  EXPECT_NEAR(j["z2_x"].get<double>(), std::tan(20 * deg), 5e-5);
  EXPECT_NEAR(j["z2_y"].get<double>(), 0.0, 5e-5);
  EXPECT_NEAR(j["extent_m"][0].get<double>(), 0.04, 1e-7);
  EXPECT_TRUE(fs::exists(dir / "joint.ply"));
}

TEST_F(ImportTool, CropAndShearAzimuth) {
  rj::write_mesh(sawtooth_mm(0), dir / "scan.ply");
  ToolRun r = run("scan.ply --units mm --crop 30mm,10mm --report r.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("assuming"), std::string::npos);
  nlohmann::json j = report();
  EXPECT_NEAR(j["extent_m"][0].get<double>(), 0.03, 1e-9);
  EXPECT_NEAR(j["extent_m"][1].get<double>(), 0.01, 1e-9);
  // assimp reads in single precision: slopes to 5e-5, angles to 3e-3 degrees.
  EXPECT_NEAR(j["z2_x"].get<double>(), std::tan(20 * deg), 5e-5);
  r = run("scan.ply --scale 0.001 --shear-azimuth 90deg --report r.json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = report();
  EXPECT_NEAR(j["z2_x"].get<double>(), 0.0, 5e-5);
  EXPECT_NEAR(j["z2_y"].get<double>(), std::tan(20 * deg), 5e-5);
  // The ridges now run along x: the shear (+x) meets no facing slope, ±y do.
  EXPECT_NEAR(j["directional"][0]["theta_max_deg"].get<double>(), 0.0, 3e-3);
  EXPECT_NEAR(j["directional"][6]["theta_max_deg"].get<double>(), 20.0, 3e-3);
}

TEST_F(ImportTool, ImplausibleExtentIsWarned) {
  rj::write_mesh(sawtooth_mm(0), dir / "scan.obj");
  const ToolRun r = run("scan.obj --units m --sampling 0.5m --report r.json"); // 40 m long
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("implausible for a joint specimen"), std::string::npos) << r.err;
  const ToolRun small = run("scan.obj --scale 1e-6 --sampling 1e-6 --report r.json"); // 40 µm
  ASSERT_EQ(small.code, 0) << small.err;
  EXPECT_NE(small.err.find("implausible"), std::string::npos) << small.err;
}

TEST_F(ImportTool, RepairedDefectsAreWarnedWithCounts) {
  // A 4 x 4 mm grid of 1 mm squares (vertex (i, j) is number 5 i + j + 1), the square at
  // (1, 1) left out (a hole), one face repeated, one with collinear corners, and a fin
  // standing on the interior edge between vertices 17 and 18 (an edge of three triangles).
  std::ostringstream obj;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) obj << "v " << i << ' ' << j << " 0\n";
  obj << "v 3 1.5 1\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i == 1 && j == 1) continue;
      const int a = 5 * i + j + 1, b = 5 * (i + 1) + j + 1;
      obj << "f " << a << ' ' << b << ' ' << b + 1 << "\nf " << a << ' ' << b + 1 << ' ' << a + 1
          << '\n';
    }
  obj << "f 1 6 7\nf 1 2 3\nf 17 18 26\n";
  write("defects.obj", obj.str());
  const ToolRun r = run("defects.obj --units cm --sampling 1mm --report r.json");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* warning :
       {"1 degenerate (zero-area) triangles removed", "1 duplicate triangles removed",
        "1 non-manifold edges", "1 holes in the surface"})
    EXPECT_NE(r.err.find(warning), std::string::npos) << warning << "\n" << r.err;
  const nlohmann::json j = report();
  EXPECT_EQ(j["defects"]["holes"], 1);
  EXPECT_EQ(j["defects"]["non_manifold_edges"], 1);
}

TEST_F(ImportTool, BadInputsGiveOneClearLineAndNoOutput) {
  write("empty.stl", "");
  write("junk.stl", "this is not a mesh at all\n");
  write("none.stl", "solid empty\nendsolid empty\n");
  write("nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"
                   "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n");
  write("inf.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n");
  // A fold of 5% of the area: 10 mm flat, back 1 mm while rising, 11 mm flat.
  write("fold.obj", "v 0 0 0\nv 10 0 0\nv 9 0 1\nv 20 0 1\nv 0 10 0\nv 10 10 0\nv 9 10 1\n"
                    "v 20 10 1\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\n");
  rj::write_mesh(sawtooth_mm(0), dir / "huge.obj"); // read as metres below: 40 m x 20 m
  const std::pair<const char*, const char*> cases[] = {
      {"missing.stl", "missing.stl: no such file"},
      {"empty.stl", "empty.stl: empty file"},
      {"junk.stl", "junk.stl: cannot read as a mesh"},
      {"none.stl", "none.stl: contains no triangles and no points"},
      {"nan.stl", "nan.stl: 1 of 3 vertices have NaN or infinite coordinates"},
      {"inf.ply", "inf.ply: 1 of 3 vertices have NaN or infinite coordinates"},
      {"huge.obj", "needs 3.20012e+09 nodes (at most 2e8)"},
      // (4.6% once levelled: the step tilts the mean plane)
      {"fold.obj", "the surface overhangs over 4.61% of its area"},
  };
  for (const auto& [file, message] : cases) {
    const std::string units = std::string(file) == "huge.obj" ? " --units m" : " --units mm";
    const ToolRun r = run(std::string(file) + units + " -o out.vtp --report out.json");
    EXPECT_EQ(r.code, 1) << file;
    EXPECT_NE(r.err.find(std::string("rj-import: error: ")), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << file << ": " << r.err;
    const std::string last = r.err.substr(r.err.rfind("rj-import: error: "));
    EXPECT_EQ(std::count(last.begin(), last.end(), '\n'), 1) << r.err; // one line
    EXPECT_FALSE(fs::exists(dir / "out.vtp")) << file;
    EXPECT_FALSE(fs::exists(dir / "out.json")) << file;
  }
}

TEST_F(ImportTool, CommandLineMistakesExitWithTwo) {
  rj::write_mesh(sawtooth_mm(0), dir / "scan.stl");
  const std::pair<const char*, const char*> cases[] = {
      {"scan.stl --units mm --scale 0.001 -o a.vtp", "give --units or --scale, not both"},
      {"scan.stl --units inch -o a.vtp", "--units: 'inch' is not one of mm, cm, m"},
      {"scan.stl", "nothing to write"},
      {"-o a.vtp", "no INPUT file and no --synthetic KIND"},
      {"--synthetic sawtooth --size 10mm,10mm --resolution 1mm -o a.vtp", "needs --angle"},
      {"--synthetic sawtooth --angle 10deg --wavelength 5mm -o a.vtp", "needs --size"},
      {"--synthetic planar --size 10mm,10mm --resolution 1mm --units mm -o a.vtp",
       "--units applies to an INPUT file"},
      {"scan.stl --angle 10deg -o a.vtp", "--angle applies to --synthetic only"},
      {"scan.stl --bogus -o a.vtp", "unrecognised option '--bogus'"},
      // Boost's what() loops forever on its own placeholder text (io/option_error.hpp).
      {"scan.stl --%canonical_option% -o a.vtp", "unrecognised option '--%canonical_option%'"},
      {"scan.stl --rows %value% -o a.vtp", "unrecognised option '--rows'"},
  };
  for (const auto& [args, message] : cases) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "a.vtp"));
  }
  // Values with a unit or a format the tool does not know: an error (1), not a crash.
  for (const char* args :
       {"scan.stl --units mm -o a.xyz", "scan.stl --units mm --sampling 5furlong -o a.vtp",
        "scan.stl --units mm --crop 100mm,100mm -o a.vtp",
        "--synthetic bumpy --size 10mm,10mm --resolution 1mm -o a.vtp"}) {
    const ToolRun r = run(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.err.find("rj-import: error: "), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "a.vtp"));
    EXPECT_FALSE(fs::exists(dir / "a.xyz"));
  }
}

// The library says what is wrong with a parameter; the tool says which option set it.
TEST_F(ImportTool, ParameterErrorsNameTheOptionThatSetThem) {
  rj::write_mesh(sawtooth_mm(0), dir / "scan.stl");
  const std::pair<const char*, const char*> cases[] = {
      {"scan.stl --units mm --crop 100mm,100mm -o a.vtp", "rj-import: error: --crop: the crop "},
      {"scan.stl --units mm --sampling 1m -o a.vtp", "rj-import: error: --sampling: "},
      {"scan.stl --scale -1 -o a.vtp", "rj-import: error: --scale: the scale"},
      {"--synthetic bumpy --size 10mm,10mm --resolution 1mm -o a.vtp",
       "rj-import: error: --synthetic: unknown synthetic surface 'bumpy'"},
      {"--synthetic planar --size 10mm,10mm --resolution 6mm -o a.vtp",
       "rj-import: error: --resolution: synthetic surface: the resolution must be at most half"},
      {"--synthetic sawtooth --size 10mm,10mm --resolution 1mm --angle 95deg --wavelength 4mm "
       "-o a.vtp",
       "rj-import: error: --angle: "},
      {"--synthetic fractal --size 10mm,10mm --resolution 1mm --hurst 1.5 --rms 0.1mm -o a.vtp",
       "rj-import: error: --hurst: synthetic surface: the Hurst exponent"},
  };
  for (const auto& [args, message] : cases) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "a.vtp"));
  }
}

} // namespace
