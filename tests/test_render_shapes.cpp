// Pixel checks of discs, meshes coloured by value, clipped meshes, lines and the scale bar,
// all under a parallel camera looking down -z with 120 px per metre.
#include <gtest/gtest.h>

#include <cmath>

#include "render/annotations.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/scene_renderer.hpp"

using namespace rj::render;

namespace {

constexpr int W = 320, H = 240;
constexpr double kPpm = H / 2.0; // parallel scale 1 m

Camera looking_down() {
  Camera c;
  c.position = {0, 0, 10};
  c.focal_point = {0, 0, 0};
  c.view_up = {0, 1, 0};
  c.parallel_scale = 1.0;
  return c;
}

// Pixel of a point in the z = 0 plane (top-left origin).
int px(double x) {
  return static_cast<int>(std::floor(W / 2.0 + x * kPpm));
}
int py(double y) {
  return static_cast<int>(std::floor(H / 2.0 - y * kPpm));
}

int distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

struct Extent {
  int count = 0, xmin = 1 << 30, xmax = -1, ymin = 1 << 30, ymax = -1;
  double cx = 0, cy = 0;
};

template <class Pred> Extent extent(const Image& img, Pred pred) {
  Extent e;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (pred(img.at(x, y))) {
        ++e.count;
        e.cx += x + 0.5;
        e.cy += y + 0.5;
        e.xmin = std::min(e.xmin, x);
        e.xmax = std::max(e.xmax, x);
        e.ymin = std::min(e.ymin, y);
        e.ymax = std::max(e.ymax, y);
      }
  if (e.count) e.cx /= e.count, e.cy /= e.count;
  return e;
}

bool not_black(Rgb c) {
  return c.r || c.g || c.b;
}

} // namespace

TEST(RenderShapes, DiscFacingTheCameraIsACircleWhereTheCrackIs) {
  Scene s;
  const Rgb colour{40, 200, 60};
  s.discs.push_back({{{-0.4, 0.3, 0.0}}, {{0, 0, 1}}, {0.25}, {colour}, 48});
  const Image img = render_scene(s, looking_down(), W, H);
  const Extent e = extent(img, not_black);
  EXPECT_NEAR(e.cx, W / 2.0 - 0.4 * kPpm, 2.0);
  EXPECT_NEAR(e.cy, H / 2.0 - 0.3 * kPpm, 2.0);
  EXPECT_NEAR(std::sqrt(e.count / M_PI), 0.25 * kPpm, 2.0);
  // Facing the headlight, ambient + diffuse = 1 gives the colour itself.
  EXPECT_LE(distance(img.at(px(-0.4), py(0.3)), colour), 3);
}

TEST(RenderShapes, TiltedDiscIsAnEllipseFollowingItsNormal) {
  // Normal tilted 60 degrees from the view axis about x: seen from above the disc keeps its
  // full width in x and shrinks to cos 60 = 1/2 in y; the headlight dims it by the same cosine.
  const double tilt = M_PI / 3;
  Scene s;
  const Rgb colour{200, 200, 200};
  s.discs.push_back(
      {{{0.3, -0.2, 0.0}}, {{0, -std::sin(tilt), std::cos(tilt)}}, {0.4}, {colour}, 64});
  const Image img = render_scene(s, looking_down(), W, H);
  const Extent e = extent(img, not_black);
  EXPECT_NEAR(e.xmax - e.xmin + 1, 2 * 0.4 * kPpm, 2.0);
  EXPECT_NEAR(e.ymax - e.ymin + 1, 2 * 0.4 * std::cos(tilt) * kPpm, 2.0);
  EXPECT_NEAR(e.cx, W / 2.0 + 0.3 * kPpm, 2.0);
  EXPECT_NEAR(e.cy, H / 2.0 + 0.2 * kPpm, 2.0);
  const Rgb mid = img.at(px(0.3), py(-0.2));
  const double expected = 200 * (0.25 + 0.75 * std::cos(tilt));
  EXPECT_NEAR(mid.r, expected, 3.0);
}

TEST(RenderShapes, TrianglesShowTheMappedColourOfTheirValue) {
  // Two triangles of a square, damage 0 and 4 cracks/m² on a 0..5 map: the damaged one takes
  // the colour at 0.8 of the map, the other the start.
  Scene s;
  Mesh m;
  m.points = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  m.add_polygon({0, 1, 2});
  m.add_polygon({0, 2, 3});
  const Colormap map = Colormap::sequential();
  const std::vector<double> damage{0.0, 4.0};
  m.colours = map_values(damage, map, 0.0, 5.0);
  s.meshes.push_back(m);
  const Image img = render_scene(s, looking_down(), W, H);
  // Centroids of the two triangles.
  EXPECT_LE(distance(img.at(px(1.0 / 6), py(-1.0 / 6)), map.at(0.0)), 3);
  EXPECT_LE(distance(img.at(px(-1.0 / 6), py(1.0 / 6)), map.at(0.8)), 3);
  EXPECT_EQ(img.at(px(0.7), py(0.0)), (Rgb{0, 0, 0}));
}

TEST(RenderShapes, SectionClipKeepsTheFarHalfOfAMesh) {
  Scene s;
  Mesh m;
  m.points = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  m.add_polygon({0, 1, 2, 3});
  m.colours = {{255, 255, 255}};
  m.lit = false;
  s.meshes.push_back(m);
  const Scene cut = section(s, Plane{{0, 0.1, 0}, {0, 1, 0}});
  const Image img = render_scene(cut, looking_down(), W, H);
  const Extent e = extent(img, not_black);
  EXPECT_NEAR(e.ymin, py(0.5), 2.0);
  EXPECT_NEAR(e.ymax + 1, py(0.1), 2.0); // clipped at y = 0.1
  EXPECT_NEAR(e.xmax - e.xmin + 1, 1.0 * kPpm, 2.0);
}

TEST(RenderShapes, LinesAreDrawnBetweenTheirPoints) {
  Scene s;
  Lines l;
  l.points = {{-0.6, 0.2, 0}, {0.6, 0.2, 0}, {0.0, -0.6, 0}, {0.0, -0.1, 0}};
  l.segments = {{0, 1}, {2, 3}};
  l.colours = {{255, 0, 0}, {0, 0, 255}};
  l.width_px = 3;
  s.lines.push_back(l);
  const Image img = render_scene(s, looking_down(), W, H);
  const Extent red = extent(img, [](Rgb c) { return c.r > 200 && c.g < 30 && c.b < 30; });
  const Extent blue = extent(img, [](Rgb c) { return c.b > 200 && c.r < 30 && c.g < 30; });
  EXPECT_NEAR(red.xmax - red.xmin + 1, 1.2 * kPpm, 3.0);
  EXPECT_NEAR(red.cy, H / 2.0 - 0.2 * kPpm, 2.0);
  EXPECT_LE(red.ymax - red.ymin + 1, 4);
  EXPECT_NEAR(blue.ymax - blue.ymin + 1, 0.5 * kPpm, 3.0);
  EXPECT_NEAR(blue.cx, W / 2.0, 2.0);
}

TEST(RenderShapes, ScaleBarHasItsLabelledLengthInPixels) {
  Scene s;
  s.spheres.push_back({{{0, 0, 0}}, {0.1}, {{255, 0, 0}}, true});
  s.scale_bar = true;
  const Image img = render_scene(s, looking_down(), W, H);
  // Widest run of white pixels in the lower left quarter: the bar.
  int best = 0;
  for (int y = H / 2; y < H; ++y) {
    int run = 0;
    for (int x = 0; x < W / 2; ++x) {
      run = img.at(x, y) == Rgb{255, 255, 255} ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  // At most a fifth of the width: 0.2 * 320 px / 120 px/m = 0.533 m, rounded down to 0.5 m.
  const double length = round_scale_length(0.2 * W / kPpm);
  EXPECT_DOUBLE_EQ(length, 0.5);
  EXPECT_NEAR(best, length * kPpm, 2.0);
}
