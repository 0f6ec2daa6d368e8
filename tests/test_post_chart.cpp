// Charts drawn off-screen: a known line in a known colour lands on the expected pixels, markers
// sit where their data are, the envelope figure shows the measured points and the fitted line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include <filesystem>
#include <map>
#include <memory>
#include <unistd.h>

#include "joint/joint_surface.hpp"
#include "post/report.hpp"
#include "render/camera.hpp"
#include "render/chart.hpp"
#include "render/colormap.hpp"
#include "render/post_figures.hpp"
#include "state/model_state.hpp"
#include "test_render_joint_model.hpp"

using namespace rj::render;
namespace fs = std::filesystem;

namespace {

bool near_colour(Rgb a, Rgb b, int tol = 40) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

// Whether a pixel of colour c lies within r pixels of (x, y).
bool colour_near(const Image& im, double x, double y, Rgb c, int r = 3) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int px = static_cast<int>(std::lround(x)) + dx,
                py = static_cast<int>(std::lround(y)) + dy;
      if (px >= 0 && py >= 0 && px < im.width && py < im.height && near_colour(im.at(px, py), c))
        return true;
    }
  return false;
}

ChartSpec diagonal() {
  ChartSpec spec;
  spec.title = "diagonal";
  spec.x_title = "x (m)";
  spec.y_title = "y (m)";
  spec.width = 500;
  spec.height = 400;
  spec.x_range = std::make_pair(0.0, 10.0);
  spec.y_range = std::make_pair(0.0, 10.0);
  spec.series.push_back({"red line", {0, 10}, {0, 10}, {255, 0, 0}, ChartStyle::line, 3, 10});
  spec.series.push_back({"blue point", {3}, {7}, {0, 0, 255}, ChartStyle::points, 2, 14});
  spec.legend = false;
  return spec;
}

} // namespace

TEST(PostChart, LineAndMarkerWhereTheDataAre) {
  const ChartImage c = render_chart(diagonal());
  const Image& im = c.image;
  if (const char* keep = std::getenv("RJ_KEEP_CHART")) write_png(keep, im);
  ASSERT_EQ(im.width, 500);
  ASSERT_EQ(im.height, 400);
  // The plot area is inside the image, leaving room for the axes' labels.
  EXPECT_GT(c.plot_left, 20);
  EXPECT_LT(c.plot_right, 500);
  EXPECT_GT(c.plot_top, 5);
  EXPECT_LT(c.plot_bottom, 390);
  EXPECT_GT(c.plot_right - c.plot_left, 300);
  EXPECT_GT(c.plot_bottom - c.plot_top, 250);
  EXPECT_DOUBLE_EQ(c.x_min, 0);
  EXPECT_DOUBLE_EQ(c.x_max, 10);

  // Along the diagonal: red at 10%, 50%, 90% of the way.
  for (double t : {1.0, 5.0, 9.0}) {
    const auto [x, y] = c.to_pixel(t, t);
    EXPECT_TRUE(colour_near(im, x, y, {255, 0, 0})) << "no red near (" << x << ", " << y << ")";
  }
  // Every red pixel lies on the diagonal, and there are as many as a 3 px line needs.
  int red = 0, off = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (near_colour(im.at(x, y), {255, 0, 0}, 60)) {
        ++red;
        const double u = (x - c.plot_left) / double(c.plot_right - c.plot_left);
        const double v = (c.plot_bottom - y) / double(c.plot_bottom - c.plot_top);
        // Distance from the line v = u, in pixels (roughly; the plot is nearly square).
        if (std::abs(u - v) * (c.plot_bottom - c.plot_top) / std::sqrt(2.0) > 4) ++off;
      }
  EXPECT_GT(red, 400);
  EXPECT_EQ(off, 0);
  // Off the line (upper left, lower right of the plot): background.
  for (auto [px, py] : {c.to_pixel(2, 8), c.to_pixel(8, 2)})
    EXPECT_FALSE(colour_near(im, px, py, {255, 0, 0}, 5));
  // The marker.
  const auto [bx, by] = c.to_pixel(3, 7);
  EXPECT_TRUE(colour_near(im, bx, by, {0, 0, 255}, 2));
  EXPECT_FALSE(colour_near(im, c.to_pixel(7, 3).first, c.to_pixel(7, 3).second, {0, 0, 255}, 8));

  // Not blank: mostly white, with dark axes and text.
  int white = 0, dark = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const Rgb p = im.at(x, y);
      white += p == Rgb{255, 255, 255};
      dark += p.r < 80 && p.g < 80 && p.b < 80;
    }
  EXPECT_GT(white, im.width * im.height / 2);
  EXPECT_GT(dark, 300);
  // The x axis is a dark line along the bottom of the plot area.
  EXPECT_TRUE(colour_near(im, (c.plot_left + c.plot_right) / 2.0, c.plot_bottom, {0, 0, 0}, 2));
}

TEST(PostChart, LegendDrawsTheLabelColour) {
  ChartSpec spec = diagonal();
  spec.legend = true;
  spec.legend_corner = ChartSpec::Corner::top_left;
  const ChartImage c = render_chart(spec);
  // The legend's red swatch is in the upper-left quarter of the plot area, away from the
  // diagonal's red (which is in the lower left and the upper right).
  bool found = false;
  const int x_end = c.plot_left + (c.plot_right - c.plot_left) / 3;
  const int y_end = c.plot_top + (c.plot_bottom - c.plot_top) / 4;
  for (int y = c.plot_top; y < y_end && !found; ++y)
    for (int x = c.plot_left + 1; x < x_end && !found; ++x) {
      const double u = (x - c.plot_left) / double(c.plot_right - c.plot_left);
      const double v = (c.plot_bottom - y) / double(c.plot_bottom - c.plot_top);
      found = v - u > 0.3 && near_colour(c.image.at(x, y), {255, 0, 0});
    }
  EXPECT_TRUE(found);
}

TEST(PostChart, BadSpecsAreRefused) {
  ChartSpec spec = diagonal();
  spec.series[0].y.push_back(3);
  EXPECT_THROW(render_chart(spec), std::invalid_argument);
  spec = diagonal();
  spec.series[1].y[0] = NAN;
  EXPECT_THROW(render_chart(spec), std::invalid_argument);
  spec = diagonal();
  spec.series.clear();
  EXPECT_THROW(render_chart(spec), std::invalid_argument);
  spec = diagonal();
  spec.x_range = std::make_pair(1.0, 1.0);
  EXPECT_THROW(render_chart(spec), std::invalid_argument);
}

TEST(PostChart, EnvelopeShowsPointsAndFits) {
  // Peaks on τ = σn tan 40°: Patton's line passes through every measured point.
  std::vector<rj::post::Run> runs(3);
  const double sn[] = {1e6, 5e6, 10e6};
  const double t40 = std::tan(40 * std::numbers::pi / 180);
  for (int i = 0; i < 3; ++i) {
    runs[i].name = std::to_string(i);
    runs[i].summary.normal_stress_pa = sn[i];
    runs[i].summary.peak_shear_stress_pa = sn[i] * t40;
    runs[i].curve = {{0, 0, 0, 0, sn[i]}, {1, 1e-3, 1e-5, sn[i] * t40, sn[i]}};
  }
  const rj::post::Analysis a = rj::post::analyse(runs, {});
  PostFigureOptions o;
  o.chart_width = 800;
  o.chart_height = 600;
  const ChartSpec spec = envelope_chart(a, o);
  const ChartImage c = render_chart(spec);
  for (int i = 0; i < 3; ++i) {
    const auto [x, y] = c.to_pixel(sn[i] / 1e6, sn[i] * t40 / 1e6);
    EXPECT_TRUE(colour_near(c.image, x, y, {0, 0, 0}, 1)) << "measured point " << i;
  }
  // The Patton line (colour 1) between the points, at 7.5 MPa.
  const auto [x, y] = c.to_pixel(7.5, 7.5 * t40);
  EXPECT_TRUE(colour_near(c.image, x, y, categorical(1), 3));
  // The axes start at zero and reach past the largest normal stress.
  EXPECT_DOUBLE_EQ(c.x_min, 0);
  EXPECT_GT(c.x_max, 10);
  EXPECT_GT(c.y_max, 10 * t40);

  // Curves: one line per run in the run's colour, labelled by normal stress.
  const ChartSpec curves = shear_curves_chart(a, o);
  ASSERT_EQ(curves.series.size(), 3u);
  EXPECT_EQ(curves.series[1].label, "5 MPa");
  EXPECT_EQ(curves.series[2].colour, categorical(2));
  EXPECT_DOUBLE_EQ(curves.series[2].x[1], 1.0); // mm
  EXPECT_DOUBLE_EQ(curves.series[2].y[1], 10 * t40);
  const ChartSpec cracks = crack_curves_chart(a, o);
  ASSERT_EQ(cracks.series.size(), 3u);
  EXPECT_EQ(cracks.series[0].label, "1 MPa");
  const ChartSpec dil = dilation_curves_chart(a, o);
  EXPECT_DOUBLE_EQ(dil.series[0].y[1], 1e-2); // mm
}

namespace {

// A 16 x 8 mm block of particles cut by a planar joint at z = 0 made of two halves (x < 0 and
// x > 0, two triangles each); five cracks lie on the joint over the x < 0 half.
rj::Model jointed_block() {
  rj::Model m;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 8; ++i) {
        const uint32_t id = m.particles.add(
            rj::Vec3(-7e-3 + 2e-3 * i, -3e-3 + 2e-3 * j, -3e-3 + 2e-3 * k), 1e-3, 2650);
        (void)id;
      }
  rj::TriangleMesh mesh;
  for (double x : {-8e-3, 0.0, 8e-3})
    for (double y : {-4e-3, 4e-3}) mesh.vertices.emplace_back(x, y, 0.0);
  // Vertices: 0 (-8,-4) 1 (-8,4) 2 (0,-4) 3 (0,4) 4 (8,-4) 5 (8,4); counter-clockwise from +z.
  mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {2, 4, 5}, {2, 5, 3}};
  m.joint = std::make_shared<rj::JointSurface>(mesh);
  for (int c = 0; c < 5; ++c) {
    rj::Crack crack;
    crack.position = rj::Vec3(-6e-3 + 1e-3 * c, -1e-3 + 0.5e-3 * c, 0.0);
    crack.normal = rj::Vec3(0, 0, 1);
    crack.size = 0.8e-3;
    crack.mode = rj::CrackMode::tension;
    crack.on_joint = true;
    m.cracks.push_back(crack);
  }
  return m;
}

} // namespace

TEST(PostChart, DamageMapShowsTheDamagedHalfOfTheJoint) {
  const fs::path dir = fs::temp_directory_path() / ("rj_post_damage_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  rj::save_model(dir / "final.vtp", jointed_block());
  PostFigureOptions o;
  std::string used;
  const Image im = damage_map(dir / "final.vtp", o, used);
  if (const char* keep = std::getenv("RJ_KEEP_DAMAGE")) write_png(keep, im);
  fs::remove_all(dir);
  EXPECT_EQ(used, "joint-damage, top view");
  ASSERT_EQ(im.width, o.map_width);
  // Left of the colour bar: the damaged half in the map's top colour, the other in its bottom
  // colour, the damaged one on the left (top view: x to the right).
  const Colormap map = Colormap::sequential();
  const int x_end = static_cast<int>(im.width * (1 - kColourBarReserve));
  long hot = 0, cold = 0;
  double hot_x = 0, cold_x = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < x_end; ++x) {
      const Rgb p = im.at(x, y);
      if (near_colour(p, map.at(1.0), 12)) ++hot, hot_x += x;
      if (near_colour(p, map.at(0.0), 12)) ++cold, cold_x += x;
    }
  EXPECT_GT(hot, 5000);
  EXPECT_GT(cold, 5000);
  EXPECT_LT(hot_x / std::max(hot, 1L), cold_x / std::max(cold, 1L));
}

TEST(PostChart, EnsembleEnvelopeDrawsMeansWithErrorBars) {
  // Three seeds at 2, 6 and 10 MPa, peaks at mean − d, mean − d, mean + 2d: the sample standard
  // deviation is √3·d, so the bars reach ±1.73 d while the grey seed points sit at −d and +2d.
  std::vector<rj::post::Run> runs;
  const double sn[] = {2e6, 6e6, 10e6}, d = 0.3e6, off[] = {-1, -1, 2};
  for (int i = 0; i < 3; ++i)
    for (int seed = 0; seed < 3; ++seed) {
      rj::post::Run r;
      r.name = std::to_string(i) + "_" + std::to_string(seed);
      r.summary.normal_stress_pa = sn[i];
      r.summary.peak_shear_stress_pa = 0.7 * sn[i] + off[seed] * d;
      r.curve = {{0, 0, 0, 0, sn[i]}, {1, 1e-3, 1e-5, r.summary.peak_shear_stress_pa, sn[i]}};
      runs.push_back(r);
    }
  const rj::post::Analysis a = rj::post::analyse(runs, {});
  ASSERT_TRUE(a.ensemble());
  PostFigureOptions o;
  o.chart_width = 900;
  o.chart_height = 700;
  const ChartImage c = render_chart(envelope_chart(a, o));
  const Rgb black{0, 0, 0}, grey{150, 150, 150};
  const double sd = std::sqrt(3.0) * d;
  for (int i = 0; i < 3; ++i) {
    const double x = sn[i] / 1e6, mean = 0.7 * sn[i] / 1e6;
    // The mean's marker, and the bar above and below it out to ±sd, capped there.
    EXPECT_TRUE(
        colour_near(c.image, c.to_pixel(x, mean).first, c.to_pixel(x, mean).second, black, 1));
    for (double f : {-0.9, -0.6, 0.6, 0.9}) {
      const auto [px, py] = c.to_pixel(x, mean + f * sd / 1e6);
      EXPECT_TRUE(colour_near(c.image, px, py, black, 1)) << "bar at " << f << " sd, point " << i;
    }
    for (double f : {-1.0, 1.0}) {
      const auto [px, py] = c.to_pixel(x, mean + f * sd / 1e6);
      EXPECT_TRUE(colour_near(c.image, px - 4, py, black, 1)) << "cap, point " << i;
      EXPECT_TRUE(colour_near(c.image, px + 4, py, black, 1)) << "cap, point " << i;
      // Nothing black beyond the cap: the bar stops at one standard deviation.
      const auto [qx, qy] = c.to_pixel(x, mean + f * 1.12 * sd / 1e6);
      EXPECT_FALSE(colour_near(c.image, qx, qy, black, 1)) << "beyond the cap, point " << i;
    }
    // Every seed's own peak, in grey.
    const auto [gx, gy] = c.to_pixel(x, mean + 2 * d / 1e6);
    EXPECT_TRUE(colour_near(c.image, gx, gy, grey, 1)) << "seed point " << i;
  }
}

// A run whose frames hold the jointed model of test_render_joint_model.hpp: at the start no
// crack; halfway (2 mm, the upper block moved on by 4 mm) a crack in the upper wall, of the bond
// that was over (2, 1) mm; at the end also one in the lower wall, over (-4, -3) mm.
TEST(PostChart, WallDamageMapsFollowEachWallOverTheTest) {
  const fs::path dir = fs::temp_directory_path() / ("rj_post_walls_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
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
  rj::save_model(dir / "frames" / "frame_0000.vtp", m);
  for (size_t k = 0; k < m.particles.size(); ++k)
    if (m.particles.side[k] > 0) m.particles.x[k] += rj::Vec3(4e-3, 0, 0);
  m.cracks.push_back(crack(particle_at(3, 2, 1), particle_at(4, 2, 1)));
  rj::save_model(dir / "frames" / "frame_0001.vtp", m);
  m.cracks.push_back(crack(particle_at(0, 0, 0), particle_at(1, 0, 0)));
  rj::save_model(dir / "frames" / "frame_0002.vtp", m);
  rj::save_model(dir / "final.vtp", m);

  std::vector<rj::post::Run> runs(2);
  for (int i = 0; i < 2; ++i) {
    runs[i].name = "r" + std::to_string(i);
    runs[i].dir = dir;
    runs[i].summary.normal_stress_pa = 1e6 * (i + 1);
    runs[i].summary.peak_shear_stress_pa = 0.8e6 * (i + 1);
    runs[i].summary.peak_shear_displacement_m = 0.1e-3;
    for (double ds : {0.0, 2e-3, 4e-3})
      runs[i].curve.push_back({ds / 1e-3, ds, 0, 0.5e6, 1e6 * (i + 1)});
  }
  runs[0].final_state = dir / "final.vtp";
  const std::vector<rj::render::WallDamageMoment> moments = wall_damage_moments(runs[0]);
  ASSERT_EQ(moments.size(), 3u);
  EXPECT_EQ(moments[0].state.filename(), "frame_0000.vtp"); // nearest the peak at 0.1 mm
  EXPECT_EQ(moments[1].state.filename(), "frame_0001.vtp"); // nearest 2.05 mm
  EXPECT_DOUBLE_EQ(moments[1].shear_displacement_m, 2e-3);
  EXPECT_EQ(moments[2].moment, "at the end");

  const rj::post::Analysis a = rj::post::analyse(runs, {});
  PostFigureOptions o;
  const std::vector<DrawnFigure> drawn = draw_post_figures(a, o, {});
  fs::remove_all(dir);
  std::map<std::string, const Image*> maps;
  for (const DrawnFigure& f : drawn)
    if (f.figure.kind == "wall_damage" && f.figure.run == "r0") maps[f.figure.file] = &f.image;
  ASSERT_EQ(maps.size(), 6u);
  // Where the hottest colour lies, as a share of the surface's extent across the image (the
  // surface spans x from -6 to 6 mm; the part left of the colour bar).
  const Colormap map = Colormap::sequential();
  auto hot_at = [&](const std::string& file) {
    const Image& im = *maps.at(file);
    const int x_end = static_cast<int>(im.width * (1 - kColourBarReserve));
    int left = im.width, right = -1;
    long hot = 0;
    double sum = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < x_end; ++x) {
        const Rgb p = im.at(x, y);
        if (near_colour(p, map.at(0.0), 12) || near_colour(p, map.at(1.0), 12))
          left = std::min(left, x), right = std::max(right, x);
        if (near_colour(p, map.at(1.0), 12)) ++hot, sum += x;
      }
    return hot ? (sum / hot - left) / std::max(1, right - left) : -1.0;
  };
  const std::string s = "wall_damage_1_r0_";
  EXPECT_LT(hot_at(s + "upper_at_the_peak.png"), 0); // nothing yet
  EXPECT_LT(hot_at(s + "lower_after_the_peak.png"), 0);
  // The upper wall's crack sits over (2, 1) mm, 8/12 across, where its bond was, not at 6 mm
  // where it broke after the block had moved on; the lower one's over (-4, -3) mm, 2/12.
  EXPECT_NEAR(hot_at(s + "upper_after_the_peak.png"), 8.0 / 12, 0.12);
  EXPECT_NEAR(hot_at(s + "upper_at_the_end.png"), 8.0 / 12, 0.12);
  EXPECT_NEAR(hot_at(s + "lower_at_the_end.png"), 2.0 / 12, 0.12);
}

TEST(PostChart, ScaleChartDrawsEachLengthsPeakAndTheMeanOfItsSeeds) {
  // 5 MPa on boxes of 20, 40 and 80 mm (two seeds at 40 mm: 4.8 and 5.2 MPa, their walls
  // 0.02 mm apart, as two seeds' packings stand), and 10 MPa at one length only, which is no
  // scale series.
  std::vector<rj::post::Run> runs;
  auto run = [&](double sn, double length, double peak, double dp) {
    rj::post::Run r;
    r.name = std::to_string(runs.size());
    r.summary.normal_stress_pa = sn;
    r.summary.box_length_m = length;
    r.summary.peak_shear_stress_pa = peak;
    r.summary.peak_shear_displacement_m = dp;
    r.curve = {{0, 0, 0, 0, sn}, {1, 1e-3, 0, peak, sn}};
    runs.push_back(r);
  };
  run(5e6, 0.02, 6e6, 0.5e-3);
  run(5e6, 0.03999, 4.8e6, 0.8e-3);
  run(5e6, 0.04001, 5.2e6, 0.8e-3);
  run(5e6, 0.08, 4e6, 1.2e-3);
  run(10e6, 0.04, 9e6, 0.7e-3);
  const rj::post::Analysis a = rj::post::analyse(runs, {});
  const std::vector<rj::post::StressGroup> g = scale_groups(a);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].runs.size(), 4u);
  PostFigureOptions o;
  o.chart_width = 800;
  o.chart_height = 600;
  const ChartSpec spec = scale_chart(a, o, false);
  ASSERT_EQ(spec.series.size(), 2u); // the line through the means, the dots of every run
  ASSERT_EQ(spec.series[0].x.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(spec.series[0].x[k], 20.0 * (1 << k), 1e-9) << k;
  EXPECT_NEAR(spec.series[0].y[1], 5.0, 1e-12);
  const ChartImage c = render_chart(spec);
  for (const auto& [x, y] : {std::pair{20.0, 6.0}, {39.99, 4.8}, {40.01, 5.2}, {80.0, 4.0}}) {
    const auto [px, py] = c.to_pixel(x, y);
    EXPECT_TRUE(colour_near(c.image, px, py, categorical(0), 1)) << x << " mm, " << y << " MPa";
  }
  // The line passes through the 40 mm mean (5 MPa), between the two seeds' dots.
  const auto [mx, my] = c.to_pixel(30.0, 5.5);
  EXPECT_TRUE(colour_near(c.image, mx, my, categorical(0), 2));
  const ChartSpec d = scale_chart(a, o, true);
  EXPECT_EQ(d.series[0].y, (std::vector<double>{0.5, 0.8, 1.2})); // mm, growing with length
}
