// rj-render end to end: a state file written with write_vtp, the tool run as a process, the PNG
// decoded and its pixels checked; bad input gives one error line and no image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "io/vtk_xml.hpp"
#include "render/colormap.hpp"
#include "render/image.hpp"
#include "state/model_state.hpp"
#include "test_render_joint_model.hpp"

namespace fs = std::filesystem;
using namespace rj::render;

namespace {

struct ToolRun {
  int code = -1;
  std::string err;
};

ToolRun run_tool(const std::string& args, const fs::path& dir,
                 const std::string& err_name = "stderr.txt") {
  const fs::path err = dir / err_name;
  const std::string cmd =
      std::string(RJ_BIN_DIR) + "/rj-render " + args + " 2>" + err.string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A 10 x 5 x 6 block of particles of radius 1 mm on a 2 mm grid: the lower three layers on
// side -1, the upper three on side +1; "height_m" is z, "u_m" a vector (x, 0, 0).
rj::vtk::PolyData block() {
  rj::vtk::PolyData d;
  std::vector<double> r, side, height, u;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 10; ++i) {
        const double x = -9e-3 + 2e-3 * i, y = -4e-3 + 2e-3 * j, z = -5e-3 + 2e-3 * k;
        d.points.insert(d.points.end(), {x, y, z});
        r.push_back(1e-3);
        side.push_back(k < 3 ? -1 : 1);
        height.push_back(z);
        u.insert(u.end(), {x, 0.0, 0.0});
      }
  const auto n = static_cast<int64_t>(r.size());
  for (int64_t i = 0; i < n; ++i) {
    d.verts.connectivity.push_back(i);
    d.verts.offsets.push_back(i + 1);
  }
  d.point_data.push_back({"radius_m", 1, r});
  std::vector<int32_t> side_i(side.begin(), side.end());
  d.point_data.push_back({"side", 1, side_i});
  d.point_data.push_back({"height_m", 1, height});
  d.point_data.push_back({"u_m", 3, u});
  return d;
}

class RenderTool : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("rj_render_tool_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    state = dir / "state.vtp";
    rj::vtk::write_vtp(state, block());
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir, state;
};

int colour_distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

} // namespace

TEST_F(RenderTool, FrontViewShowsLowerSideBelowUpperSide) {
  const fs::path png = dir / "front.png";
  const ToolRun r = run_tool(state.string() + " -o " + png.string() +
                                 " --view front --width 400 --height 300 --no-scale-bar",
                             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(png);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  // The block is 20 x 12 mm (with radii) framed with 5 % margins in the left 84 % of the
  // width (the legend takes the rest): 20 mm fill 90 % of 336 px, and z = 0 is the middle row.
  const double ppm = 0.9 * 0.84 * 400 / 20e-3;
  // Sphere centres in the front row: z = -3 mm (lower) and +3 mm (upper); look at the
  // brightest spot of a sphere, its centre, where the lit colour equals the colour itself.
  const int cx = static_cast<int>(0.42 * 400) + static_cast<int>(std::lround(-1e-3 * ppm));
  const int y_low = 150 + static_cast<int>(std::lround(3e-3 * ppm));
  const int y_up = 150 - static_cast<int>(std::lround(3e-3 * ppm));
  EXPECT_LE(colour_distance(img.at(cx, y_low), categorical(0)), 12);
  EXPECT_LE(colour_distance(img.at(cx, y_up), categorical(1)), 12);
  // Outside the block: background.
  EXPECT_EQ(img.at(5, 5), (Rgb{0, 0, 0}));
  EXPECT_EQ(img.at(168, 150 - static_cast<int>(7.5e-3 * ppm)), (Rgb{0, 0, 0}));
  // The legend in the right strip shows both side colours as flat squares (12 px: the font
  // size at this height), and the model stays out of the strip.
  int below = 0, above = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 336; x < img.width; ++x) {
      below += img.at(x, y) == categorical(0);
      above += img.at(x, y) == categorical(1);
    }
  EXPECT_GE(below, 100);
  EXPECT_GE(above, 100);
  for (int y = 0; y < img.height; ++y)
    for (int x = 336; x < 344; ++x) EXPECT_EQ(img.at(x, y), (Rgb{0, 0, 0})) << x << "," << y;
}

TEST_F(RenderTool, ColourByScalarArrayFollowsTheMapAndDrawsAColourBar) {
  const fs::path png = dir / "height.png";
  const ToolRun r = run_tool(state.string() + " -o " + png.string() +
                                 " --view front --color height_m --width 400 --height 300",
                             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(png);
  // The colour bar keeps the right 16 % free: the block is centred in the left 84 %, its
  // 20 mm filling 90 % of that width (the height would allow more).
  const double ppm = 0.9 * 0.84 * 400 / 20e-3;
  const Colormap map = Colormap::sequential();
  // Bottom and top layers take the ends of the map (range is the array's: -5 mm .. +5 mm).
  const int cx = static_cast<int>(0.42 * 400) + static_cast<int>(std::lround(-1e-3 * ppm));
  const int y_bottom = 150 + static_cast<int>(std::lround(5e-3 * ppm));
  const int y_top = 150 - static_cast<int>(std::lround(5e-3 * ppm));
  EXPECT_LE(colour_distance(img.at(cx, y_bottom), map.at(0.0)), 12);
  EXPECT_LE(colour_distance(img.at(cx, y_top), map.at(1.0)), 12);
  // The colour bar in the right margin holds both end colours of the map.
  int low_hits = 0, high_hits = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 340; x < img.width; ++x) {
      low_hits += colour_distance(img.at(x, y), map.at(0.0)) <= 6;
      high_hits += colour_distance(img.at(x, y), map.at(1.0)) <= 6;
    }
  EXPECT_GT(low_hits, 20);
  EXPECT_GT(high_hits, 20);
}

TEST_F(RenderTool, TopAndIsoViewsRender) {
  for (const char* view : {"top", "iso"}) {
    const fs::path png = dir / (std::string(view) + ".png");
    const ToolRun r = run_tool(state.string() + " -o " + png.string() + " --view " + view +
                                   " --color u_m --width 200 --height 150",
                               dir);
    ASSERT_EQ(r.code, 0) << view << ": " << r.err;
    const Image img = read_png(png);
    int lit = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) lit += !(img.at(x, y) == Rgb{0, 0, 0});
    // The block covers a good part of the frame in every view.
    EXPECT_GT(lit, img.width * img.height / 5) << view;
  }
}

TEST_F(RenderTool, SectionShowsFlatCutDiscs) {
  const fs::path png = dir / "section.png";
  const ToolRun r = run_tool(state.string() + " -o " + png.string() +
                                 " --view section --color height_m --width 200 --height 150",
                             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(png);
  // As the front view with a colour bar; the plane y = 0 goes through the middle row of
  // centres, so every cut disc has the full 1 mm radius.
  const double ppm = 0.9 * 0.84 * 200 / 20e-3;
  auto pixel = [&](double x, double z) {
    return img.at(static_cast<int>(0.42 * 200 + x * ppm), static_cast<int>(75 - z * ppm));
  };
  const Colormap map = Colormap::sequential();
  // Cut faces are unlit: the exact colour at the centre and near the rim alike.
  EXPECT_LE(colour_distance(pixel(-1e-3, -5e-3), map.at(0.0)), 2);
  EXPECT_LE(colour_distance(pixel(-1e-3 + 0.7e-3, -5e-3), map.at(0.0)), 2);
  EXPECT_LE(colour_distance(pixel(1e-3, 5e-3), map.at(1.0)), 2);
  // Between four discs (1.41 mm from their centres) the section has a hole.
  EXPECT_EQ(pixel(0.0, -4e-3), (Rgb{0, 0, 0}));
  EXPECT_EQ(pixel(2e-3, 2e-3), (Rgb{0, 0, 0}));
}

TEST_F(RenderTool, WallDamageSequenceChangesWhereTheDamageGrows) {
  // The jointed model of test_render_joint_model.hpp over three frames: no crack; a crack in
  // the upper wall (its bond over (2, 1) mm) after the block moved 4 mm; then one in the lower
  // wall too. Drawn by upper-wall-damage on one camera and colour range, the second frame
  // differs from the first only around (2, 1) mm, and the third is the second again.
  const fs::path run = dir / "walls";
  fs::create_directories(run);
  rj::Model m = rj::test::joint_model();
  for (rj::ParallelBond& b : m.bonds) b.broken = rj::CrackMode::none;
  m.particles.x0 = m.particles.x;
  auto crack = [&](uint32_t a, uint32_t b) {
    rj::Crack c =
        rj::test::crack_at(0.5 * (m.particles.x[a] + m.particles.x[b]), rj::CrackMode::tension);
    c.id_i = m.particles.id[a];
    c.id_j = m.particles.id[b];
    return c;
  };
  using rj::test::particle_at;
  rj::save_model(run / "frame_0000.vtp", m);
  for (size_t k = 0; k < m.particles.size(); ++k)
    if (m.particles.side[k] > 0) m.particles.x[k] += rj::Vec3(4e-3, 0, 0);
  m.cracks.push_back(crack(particle_at(3, 2, 1), particle_at(4, 2, 1)));
  rj::save_model(run / "frame_0001.vtp", m);
  m.cracks.push_back(crack(particle_at(0, 0, 0), particle_at(1, 0, 0)));
  rj::save_model(run / "frame_0002.vtp", m);
  rj::vtk::write_pvd(run / "frames.pvd",
                     {{0.0, "frame_0000.vtp"}, {1.0, "frame_0001.vtp"}, {2.0, "frame_0002.vtp"}});
  const fs::path out = dir / "png";
  const ToolRun r = run_tool(run.string() + " -o " + out.string() +
                                 " --view top --color upper-wall-damage --width 600 --height 400",
                             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image a = read_png(out / "frame_0000.png"), b = read_png(out / "frame_0001.png"),
              c = read_png(out / "frame_0002.png");
  // The pixels that changed, left of the colour bar: their box must be one triangle's size
  // (the surface is 12 mm across in about 480 pixels: a triangle of 4 mm is 160 pixels).
  int x0 = a.width, x1 = -1, y0 = a.height, y1 = -1, changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < static_cast<int>(0.8 * a.width); ++x) {
      if (a.at(x, y) == b.at(x, y)) continue;
      ++changed;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  ASSERT_GT(changed, 1000);
  EXPECT_LT(x1 - x0, 0.4 * a.width);
  EXPECT_LT(y1 - y0, 0.5 * a.height);
  // The triangle under (2, 1) mm changed colour: the one with corners (-2, 0), (2, 0), (2, 4)
  // mm, its box centred at (0, 2) mm of the surface's -6..6 by -4..4 mm. Binned where it
  // broke, at (6, 1) mm, the crack would have coloured the one centred at (4, 2) mm. The
  // surface's extent is found in frame 0, where all of it has the colour map's low end.
  const Colormap map = Colormap::sequential();
  int sx0 = a.width, sx1 = -1, sy0 = a.height, sy1 = -1;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < static_cast<int>(0.8 * a.width); ++x)
      if (colour_distance(a.at(x, y), map.at(0.0)) <= 12)
        sx0 = std::min(sx0, x), sx1 = std::max(sx1, x), sy0 = std::min(sy0, y),
        sy1 = std::max(sy1, y);
  const double u = (0.5 * (x0 + x1) - sx0) / (sx1 - sx0), v = (0.5 * (y0 + y1) - sy0) / (sy1 - sy0);
  EXPECT_NEAR(u, 6.0 / 12, 0.05);    // x = 0 mm (4 mm would be 10/12)
  EXPECT_NEAR(v, 1 - 6.0 / 8, 0.05); // y = 2 mm, the image's y running down
  // The lower wall's crack leaves the upper wall's map as it was.
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) ASSERT_EQ(b.at(x, y), c.at(x, y)) << x << "," << y;
}

TEST_F(RenderTool, RunDirectoryBecomesAPngSequenceWithOneCameraAndOneColourRange) {
  // Frame 0: at rest. Frame 1: the upper side moved 2 mm along x (u_m = 2 mm there).
  const fs::path run = dir / "run";
  fs::create_directories(run);
  rj::vtk::PolyData f0 = block(), f1 = block();
  std::vector<double> u0(f0.points.size(), 0.0), u1(f1.points.size(), 0.0);
  const auto& side = f1.point_array("side").as<int32_t>();
  for (size_t i = 0; i < side.size(); ++i)
    if (side[i] > 0) {
      f1.points[3 * i] += 2e-3;
      u1[3 * i] = 2e-3;
    }
  for (auto* f : {&f0, &f1})
    std::erase_if(f->point_data, [](const auto& a) { return a.name == "u_m"; });
  f0.point_data.push_back({"u_m", 3, u0});
  f1.point_data.push_back({"u_m", 3, u1});
  rj::vtk::write_vtp(run / "state_0000.vtp", f0);
  rj::vtk::write_vtp(run / "state_0001.vtp", f1);
  rj::vtk::write_pvd(run / "run.pvd", {{0.0, "state_0000.vtp"}, {1.0, "state_0001.vtp"}});

  const fs::path out = dir / "frames";
  const ToolRun r = run_tool(run.string() + " -o " + out.string() +
                                 " --view front --color u_m --width 300 --height 200",
                             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image a = read_png(out / "state_0000.png");
  const Image b = read_png(out / "state_0001.png");
  ASSERT_EQ(a.width, 300);
  ASSERT_EQ(b.height, 200);
  // Same camera and colour range: the lower side, which did not move, is pixel for pixel the
  // same in both frames (the lower 40 % of the rows, colour bar and scale bar included).
  for (int y = 120; y < 200; ++y)
    for (int x = 0; x < 300; ++x) ASSERT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
  // The range spans both frames: at rest everything has the low colour, the moved side the
  // high one (checked away from the colour bar, which holds both).
  const Colormap map = Colormap::sequential();
  int high_a = 0, high_b = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 240; ++x) {
      high_a += colour_distance(a.at(x, y), map.at(1.0)) <= 12;
      high_b += colour_distance(b.at(x, y), map.at(1.0)) <= 12;
    }
  EXPECT_EQ(high_a, 0);
  EXPECT_GT(high_b, 500);
}

// A 20 x 10 mm joint surface of two triangles at z = 0, with cell array damage (0 and 4) and
// point array height_m.
rj::vtk::PolyData surface() {
  rj::vtk::PolyData d;
  d.points = {-10e-3, -5e-3, 0, 10e-3, -5e-3, 0, 10e-3, 5e-3, 0, -10e-3, 5e-3, 0};
  d.polys.connectivity = {0, 1, 2, 0, 2, 3};
  d.polys.offsets = {3, 6};
  d.cell_data.push_back({"damage_per_m2", 1, std::vector<double>{0.0, 4.0}});
  d.point_data.push_back({"height_m", 1, std::vector<double>{0.0, 3e-3, 6e-3, 0.0}});
  return d;
}

TEST_F(RenderTool, SurfaceTrianglesTakeTheColourOfTheirCellOrMeanPointValue) {
  const fs::path file = dir / "surface.vtp";
  rj::vtk::write_vtp(file, surface());
  // Top view, colour bar: the 20 mm width fills 90 % of the left 84 % of 400 px.
  const double ppm = 0.9 * 0.84 * 400 / 20e-3;
  auto pixel = [&](const Image& img, double x, double y) {
    return img.at(static_cast<int>(0.42 * 400 + x * ppm), static_cast<int>(150 - y * ppm));
  };
  const Colormap map = Colormap::sequential();
  {
    const fs::path png = dir / "damage.png";
    const ToolRun r = run_tool(file.string() + " -o " + png.string() +
                                   " --view top --color damage_per_m2 --width 400 --height 300",
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Image img = read_png(png);
    // Centroids of the triangles: the damaged one (upper left) at the top of the map.
    EXPECT_LE(colour_distance(pixel(img, 10e-3 / 3, -5e-3 / 3), map.at(0.0)), 3);
    EXPECT_LE(colour_distance(pixel(img, -10e-3 / 3, 5e-3 / 3), map.at(1.0)), 3);
  }
  {
    const fs::path png = dir / "height.png";
    const ToolRun r = run_tool(file.string() + " -o " + png.string() +
                                   " --view top --color height_m --width 400 --height 300",
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Image img = read_png(png);
    // Means over the corners: (0 + 3 + 6) / 3 = 3 mm and (0 + 6 + 0) / 3 = 2 mm on a 2..3 mm
    // range.
    EXPECT_LE(colour_distance(pixel(img, 10e-3 / 3, -5e-3 / 3), map.at(1.0)), 3);
    EXPECT_LE(colour_distance(pixel(img, -10e-3 / 3, 5e-3 / 3), map.at(0.0)), 3);
  }
  {
    // No --color and no side array: plain grey, lit from the camera, so exactly the grey.
    const fs::path png = dir / "plain.png";
    const ToolRun r = run_tool(
        file.string() + " -o " + png.string() + " --view top --width 400 --height 300", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Image img = read_png(png);
    // No colour bar or legend: the 20 mm fill 90 % of the full width, centred.
    const double ppm_full = 0.9 * 400 / 20e-3;
    EXPECT_LE(
        colour_distance(img.at(200 + static_cast<int>(5e-3 * ppm_full), 150), Rgb{200, 200, 200}),
        3);
    EXPECT_EQ(img.at(200 + static_cast<int>(10.5e-3 * ppm_full), 150), (Rgb{0, 0, 0}));
  }
  const ToolRun bad =
      run_tool(file.string() + " -o " + (dir / "x.png").string() + " --color side", dir);
  EXPECT_EQ(bad.code, 1); // asked for "side", which needs a side array
  EXPECT_NE(bad.err.find("side"), std::string::npos) << bad.err;
}

TEST_F(RenderTool, LinesColouredByCellArrayOverAPlainContextSurface) {
  // Two bonds 1 mm above the surface, forces 0 and 10 N, drawn over the surface given by --with.
  rj::vtk::PolyData bonds;
  bonds.points = {-8e-3, 3e-3, 1e-3, 8e-3, 3e-3, 1e-3, -8e-3, -3e-3, 1e-3, 8e-3, -3e-3, 1e-3};
  bonds.lines.connectivity = {0, 1, 2, 3};
  bonds.lines.offsets = {2, 4};
  bonds.cell_data.push_back({"force_N", 1, std::vector<double>{0.0, 10.0}});
  const fs::path bonds_file = dir / "bonds.vtp", surface_file = dir / "surface.vtp";
  rj::vtk::write_vtp(bonds_file, bonds);
  rj::vtk::write_vtp(surface_file, surface());
  const fs::path png = dir / "bonds.png";
  const ToolRun r =
      run_tool(bonds_file.string() + " -o " + png.string() + " --with " + surface_file.string() +
                   " --view top --color force_N --width 400 --height 300",
               dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(png);
  // The surface (20 x 10 mm) sets the frame, as in the surface test.
  const double ppm = 0.9 * 0.84 * 400 / 20e-3;
  auto pixel = [&](double x, double y) {
    return img.at(static_cast<int>(0.42 * 400 + x * ppm), static_cast<int>(150 - y * ppm));
  };
  const Colormap map = Colormap::sequential();
  EXPECT_LE(colour_distance(pixel(0.0, 3e-3), map.at(0.0)), 3);
  EXPECT_LE(colour_distance(pixel(0.0, -3e-3), map.at(1.0)), 3);
  // Between the bonds: the context surface, plain grey, facing the light.
  EXPECT_LE(colour_distance(pixel(5e-3, 0.0), Rgb{200, 200, 200}), 3);
  // Beyond the bonds' ends but on the surface: grey, not a bond colour.
  EXPECT_LE(colour_distance(pixel(9.3e-3, 3e-3), Rgb{200, 200, 200}), 3);
}

TEST_F(RenderTool, BadInputGivesOneErrorLineAndNoImage) {
  const fs::path png = dir / "bad.png";
  struct Case {
    std::string args;
    int code;
  };
  const Case cases[] = {
      {(dir / "missing.vtp").string() + " -o " + png.string(), 1},
      {state.string() + " -o " + png.string() + " --color no_such_array", 1},
      {state.string() + " -o " + png.string() + " --view sideways", 1},
      {state.string() + " -o " + png.string() + " --width -5", 1},
      {state.string() + " -o " + png.string() + " --range 3,1", 1},
      {state.string() + " -o " + png.string() + " --no-such-option", 2},
      {state.string(), 2},
      {state.string() + " -o " + (dir / "no_dir" / "x.png").string(), 1},
      {state.string() + " -o " + png.string() + " --with " + (dir / "nothing.vtp").string(), 1},
      // Model colourings of a file without the model's field arrays.
      {state.string() + " -o " + png.string() + " --color joint-state", 1},
      {state.string() + " -o " + png.string() + " --color cracks", 1},
      {state.string() + " -o " + png.string() + " --color joint-damage", 1},
      {state.string() + " -o " + png.string() + " --color damage", 1},
      {state.string() + " -o " + png.string() + " --color cracks --damage-band=-1", 1},
      // Not a model state: nothing to export.
      {state.string() + " --export-paraview " + (dir / "pv").string(), 1},
  };
  // The runs are independent; starting them together keeps the test quick.
  std::vector<std::future<ToolRun>> runs;
  for (size_t i = 0; i < std::size(cases); ++i)
    runs.push_back(std::async(std::launch::async, run_tool, cases[i].args, dir,
                              "stderr" + std::to_string(i) + ".txt"));
  for (size_t i = 0; i < std::size(cases); ++i) {
    const Case& c = cases[i];
    const ToolRun r = runs[i].get();
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("rj-render: error: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(png)) << c.args;
  }
  // No temporary left behind either.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_TRUE(e.path().filename() == "state.vtp" ||
                e.path().filename().string().starts_with("stderr"))
        << e.path();
}
