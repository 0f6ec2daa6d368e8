// The scene layer without drawing: validation, bounds, sections, colour maps, cameras, the
// scale bar's length and label, and the cells of a state file that cannot be drawn.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "render/annotations.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/scene.hpp"
#include "render/state_scene.hpp"

using namespace rj::render;

TEST(RenderScene, SectionCutsSpheresToTheirCrossSection) {
  Scene s;
  s.spheres.push_back({{{0, 0.6, 0}, {1, 0, 0}, {2, 2.0, 0}}, {1.0, 0.5, 0.5}, {{1, 2, 3}}, true});
  const Scene cut = section(s, Plane{{0, 0, 0}, {0, 2, 0}});
  ASSERT_EQ(cut.spheres.size(), 1u);
  const Spheres& c = cut.spheres[0];
  ASSERT_EQ(c.centres.size(), 2u); // the sphere 2 m away is not cut
  EXPECT_FALSE(c.lit);
  EXPECT_NEAR(c.radii[0], std::sqrt(1.0 - 0.36), 1e-12);
  EXPECT_NEAR(c.centres[0][1], 0.0, 1e-12);
  EXPECT_NEAR(c.radii[1], 0.5, 1e-12);
  EXPECT_EQ(c.colours[1], (Rgb{1, 2, 3}));
  ASSERT_TRUE(cut.clip.has_value());
  EXPECT_NEAR(cut.clip->normal[1], 1.0, 1e-12);
}

TEST(RenderScene, SectionKeepsDiscsThatReachThePlane) {
  Scene s;
  // Disc 1 lies across the plane at 0.3 from it with radius 0.5 (reaches it); disc 2 is
  // parallel to the plane 0.3 away (cannot reach it); disc 3 is tilted 30° and at 0.3, radius
  // 0.5: it reaches 0.5·sin 30° = 0.25 < 0.3.
  s.discs.push_back({{{0, 0.3, 0}, {0, 0.3, 0}, {0, 0.3, 0}},
                     {{0, 0, 1}, {0, 1, 0}, {0, std::cos(M_PI / 6), std::sin(M_PI / 6)}},
                     {0.5, 0.5, 0.5},
                     {{10, 0, 0}, {20, 0, 0}, {30, 0, 0}}});
  const Scene cut = section(s, Plane{{0, 0, 0}, {0, 1, 0}});
  ASSERT_EQ(cut.discs.size(), 1u);
  ASSERT_EQ(cut.discs[0].centres.size(), 1u);
  EXPECT_EQ(cut.discs[0].colours[0].r, 10);
}

TEST(RenderScene, ValidateNamesTheBadItem) {
  Scene s;
  s.spheres.push_back({{{0, 0, 0}, {1, 0, 0}}, {1.0}, {{0, 0, 0}}, true});
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.spheres[0].radii = {1.0, -1.0};
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.spheres[0].radii = {1.0, 1.0};
  EXPECT_NO_THROW(s.validate());
  s.discs.push_back({{{0, 0, 0}}, {{0, 0, 0}}, {1.0}, {{0, 0, 0}}});
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.discs.clear();
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}};
  m.add_polygon({0, 1, 2});
  m.colours = {{0, 0, 0}};
  s.meshes.push_back(m);
  EXPECT_THROW(s.validate(), std::invalid_argument);
  EXPECT_THROW(Scene{}.bounds(), std::runtime_error);
}

TEST(RenderScene, BoundsIncludeRadii) {
  Scene s;
  s.spheres.push_back({{{0, 0, 0}}, {0.5}, {{0, 0, 0}}, true});
  s.lines.push_back({{{2, 0, 0}, {3, 1, -1}}, {{0, 1}}, {{0, 0, 0}}});
  const auto b = s.bounds();
  EXPECT_DOUBLE_EQ(b[0], -0.5);
  EXPECT_DOUBLE_EQ(b[1], 3.0);
  EXPECT_DOUBLE_EQ(b[2], -0.5);
  EXPECT_DOUBLE_EQ(b[3], 1.0);
  EXPECT_DOUBLE_EQ(b[4], -1.0);
  EXPECT_DOUBLE_EQ(b[5], 0.5);
}

TEST(RenderScene, SequentialMapRunsDarkToLightWithExactEnds) {
  const Colormap map = Colormap::sequential();
  EXPECT_EQ(map.at(0.0), (Rgb{48, 18, 90}));
  EXPECT_EQ(map.at(1.0), (Rgb{250, 230, 40}));
  EXPECT_EQ(map.at(-3.0), map.at(0.0));
  EXPECT_EQ(map.at(7.0), map.at(1.0));
  EXPECT_EQ(map.map(NAN, 0, 1), Colormap::nan_colour());
  EXPECT_EQ(map.map(2.5, 0, 10), map.at(0.25));
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const Rgb c = map.at(i / 100.0);
    const double luminance = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GE(luminance, last - 0.5) << i;
    last = luminance;
  }
}

TEST(RenderScene, CategoricalColoursAreDistinctAndRepeat) {
  for (int i = 0; i < categorical_count(); ++i)
    for (int j = 0; j < i; ++j) {
      const Rgb a = categorical(i), b = categorical(j);
      EXPECT_GT(std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b), 60)
          << i << " " << j;
    }
  EXPECT_EQ(categorical(categorical_count()), categorical(0));
  EXPECT_EQ(categorical(-1), categorical(categorical_count() - 1));
}

TEST(RenderScene, FrontCameraFramesTheBoxWithMarginAndReserve) {
  const std::array<double, 6> b{-0.05, 0.05, -0.025, 0.025, -0.02, 0.02};
  const Camera c = camera_for(View::front, b, 2.0, 0.05, 0.0);
  EXPECT_TRUE(c.parallel);
  // 0.1 m wide over aspect 2 needs half-height 0.025, more than the 0.02 of z; 90 % fill.
  EXPECT_NEAR(c.parallel_scale, 0.025 / 0.9, 1e-12);
  EXPECT_LT(c.position[1], b[2]);
  EXPECT_NEAR(c.view_up[2], 1.0, 1e-12);
  const Camera r = camera_for(View::front, b, 2.0, 0.05, 0.2);
  EXPECT_NEAR(r.parallel_scale, 0.025 / 0.8 / 0.9, 1e-12);
  // Shifted so that the box sits in the middle of the free 80 %.
  EXPECT_NEAR(r.focal_point[0], 0.2 * r.parallel_scale * 2.0, 1e-12);
  EXPECT_NEAR(pixels_per_metre(c, 500), 500 / (2 * c.parallel_scale), 1e-9);
  EXPECT_EQ(parse_view("section"), View::section);
  EXPECT_THROW(parse_view("side"), std::invalid_argument);
}

TEST(RenderScene, ScaleLengthIsRoundAndLabelled) {
  EXPECT_DOUBLE_EQ(round_scale_length(0.0123), 0.01);
  EXPECT_DOUBLE_EQ(round_scale_length(0.0299), 0.02);
  EXPECT_DOUBLE_EQ(round_scale_length(0.07), 0.05);
  EXPECT_DOUBLE_EQ(round_scale_length(1.0), 1.0);
  EXPECT_EQ(format_length(0.005), "5 mm");
  EXPECT_EQ(format_length(2e-4), "200 \xC2\xB5m");
  EXPECT_EQ(format_length(1.5), "1.5 m");
  EXPECT_EQ(text_colour_on({0, 0, 0}), (Rgb{255, 255, 255}));
  EXPECT_EQ(text_colour_on({255, 255, 255}), (Rgb{0, 0, 0}));
}

// Two triangles of a unit square at z = 0, with the point array "side" and a polyline.
rj::vtk::PolyData square_with_sides() {
  rj::vtk::PolyData d;
  d.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  d.polys.connectivity = {0, 1, 2, 0, 2, 3};
  d.polys.offsets = {3, 6};
  d.point_data.push_back({"side", 1, std::vector<double>{-1, -1, 1, 1}});
  return d;
}

std::string state_scene_error(const rj::vtk::PolyData& d, const std::string& by) {
  try {
    state_scene(d, {by, std::nullopt});
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The VTK reader accepts an empty cell (an offset equal to the previous one). An empty last
// polygon made the side colouring read its first point one past the end of the connectivity.
TEST(RenderScene, PolygonOfFewerThanThreePointsIsRefusedByIndex) {
  rj::vtk::PolyData d = square_with_sides();
  ASSERT_EQ(state_scene(d, {"side", std::nullopt}).meshes.at(0).polygon_count(), 2u);
  d.polys.offsets.push_back(6);
  const std::string expected = "polygon 2 (cell 2 of the file) has 0 points; a polygon needs at "
                               "least 3";
  for (const char* by : {"side", "none", "side_mean"}) {
    rj::vtk::PolyData c = d;
    c.cell_data.push_back({"side_mean", 1, std::vector<double>{-1, 1, 0}});
    EXPECT_EQ(state_scene_error(c, by), expected) << by;
  }
  // Two points, after a line cell: the index counts the file's cells in order.
  d = square_with_sides();
  d.lines.connectivity = {0, 1};
  d.lines.offsets = {2};
  d.polys.connectivity = {0, 1, 2, 0, 2};
  d.polys.offsets = {3, 5};
  EXPECT_EQ(state_scene_error(d, "side"),
            "polygon 1 (cell 2 of the file) has 2 points; a polygon needs at least 3");
}

// An empty or one-point line has no segment: it is drawn as nothing, whatever the colouring.
TEST(RenderScene, LinesOfFewerThanTwoPointsDrawNothing) {
  rj::vtk::PolyData d = square_with_sides();
  d.lines.connectivity = {0, 1, 2, 3};
  d.lines.offsets = {0, 3, 3, 4}; // empty, two segments, empty, one point
  d.point_data.push_back({"height", 1, std::vector<double>{0, 1, 2, 3}});
  for (const char* by : {"side", "none", "height"}) {
    const Scene s = state_scene(d, {by, std::nullopt});
    ASSERT_EQ(s.lines.size(), 1u) << by;
    EXPECT_EQ(s.lines[0].segments, (std::vector<std::array<int64_t, 2>>{{0, 1}, {1, 2}})) << by;
    EXPECT_NO_THROW(s.validate()) << by;
  }
  // Both segments take the colour of their line (the mean of its points), not of its
  // neighbours in the file, whose means are NaN or another value.
  const Scene s = state_scene(d, {"height", std::nullopt});
  ASSERT_EQ(s.lines[0].colours.size(), 2u);
  EXPECT_EQ(s.lines[0].colours[0], s.lines[0].colours[1]);
  EXPECT_NE(s.lines[0].colours[0], Colormap::nan_colour());
}
