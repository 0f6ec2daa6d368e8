// Pixel checks of sphere drawing: position and radius in pixels follow from a parallel camera
// of known scale, so the expected disc is exact up to rasterisation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene_renderer.hpp"

using namespace rj::render;

namespace {

constexpr int W = 320, H = 240;

// Looking down -z at the origin; the image spans 2 m vertically, so 120 px per metre.
Camera looking_down(double half_height = 1.0) {
  Camera c;
  c.position = {0, 0, 10};
  c.focal_point = {0, 0, 0};
  c.view_up = {0, 1, 0};
  c.parallel = true;
  c.parallel_scale = half_height;
  return c;
}

struct Blob {
  int count = 0;
  double cx = 0, cy = 0; // pixel centres, top-left origin
  double radius() const { return std::sqrt(count / M_PI); }
};

template <class Pred> Blob find_blob(const Image& img, Pred pred) {
  Blob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (pred(img.at(x, y))) {
        ++b.count;
        b.cx += x + 0.5;
        b.cy += y + 0.5;
      }
  if (b.count) {
    b.cx /= b.count;
    b.cy /= b.count;
  }
  return b;
}

bool reddish(Rgb c) {
  return c.r > 20 && c.g < 8 && c.b < 8;
}
bool black(Rgb c) {
  return c.r == 0 && c.g == 0 && c.b == 0;
}

Scene red_sphere(Vec3 centre, double r) {
  Scene s;
  s.background = {0, 0, 0};
  s.spheres.push_back({{centre}, {r}, {{255, 0, 0}}, true});
  return s;
}

} // namespace

TEST(RenderSphere, RedDiscAtExpectedPixelsWithExpectedRadius) {
  const Vec3 centre{0.5, 0.25, 0.0};
  const double r = 0.2;
  const Image img = render_scene(red_sphere(centre, r), looking_down(), W, H);
  ASSERT_EQ(img.width, W);
  ASSERT_EQ(img.height, H);
  const double ppm = H / 2.0; // parallel scale 1 m = half the height
  const Blob b = find_blob(img, reddish);
  EXPECT_NEAR(b.cx, W / 2.0 + centre[0] * ppm, 2.0);
  EXPECT_NEAR(b.cy, H / 2.0 - centre[1] * ppm, 2.0);
  EXPECT_NEAR(b.radius(), r * ppm, 2.0);
  // Everything else is background, and the disc is red, brightest near its centre.
  const Blob rest = find_blob(img, [](Rgb c) { return !black(c) && !reddish(c); });
  EXPECT_EQ(rest.count, 0);
  const Rgb mid = img.at(static_cast<int>(b.cx), static_cast<int>(b.cy));
  EXPECT_GT(mid.r, 200);
  EXPECT_TRUE(black(img.at(5, 5)));
  // Just outside the expected rim on four sides: black; just inside: red.
  const double px = W / 2.0 + centre[0] * ppm, py = H / 2.0 - centre[1] * ppm, rp = r * ppm;
  for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    EXPECT_TRUE(
        black(img.at(static_cast<int>(px + dx * (rp + 3)), static_cast<int>(py + dy * (rp + 3)))));
    EXPECT_TRUE(reddish(
        img.at(static_cast<int>(px + dx * (rp - 3)), static_cast<int>(py + dy * (rp - 3)))));
  }
}

TEST(RenderSphere, UnlitSphereIsFlatColour) {
  Scene s = red_sphere({0, 0, 0}, 0.3);
  s.spheres[0].lit = false;
  s.spheres[0].colours = {{40, 160, 90}};
  const Image img = render_scene(s, looking_down(), W, H);
  const Blob b = find_blob(img, [](Rgb c) { return c == Rgb{40, 160, 90}; });
  const Blob any = find_blob(img, [](Rgb c) { return !black(c); });
  EXPECT_NEAR(b.radius(), 0.3 * H / 2.0, 2.0);
  EXPECT_GE(b.count, any.count - any.count / 50); // flat up to a few rim pixels
}

TEST(RenderSphere, TwoWindowsAndTwoScenesInOneProcess) {
  const Image a = render_scene(red_sphere({-0.5, 0, 0}, 0.1), looking_down(), W, H);
  const Image b = render_scene(red_sphere({0.5, 0, 0}, 0.3), looking_down(), W, H);
  EXPECT_NEAR(find_blob(a, reddish).cx, W / 2.0 - 0.5 * H / 2.0, 2.0);
  EXPECT_NEAR(find_blob(b, reddish).cx, W / 2.0 + 0.5 * H / 2.0, 2.0);
  EXPECT_NEAR(find_blob(b, reddish).radius(), 0.3 * H / 2.0, 2.0);

  // One renderer, a new scene and a zoomed camera: the second frame shows only the new scene.
  SceneRenderer r(W, H);
  const Image c = r.render(red_sphere({0, 0.5, 0}, 0.2), looking_down());
  const Image d = r.render(red_sphere({0, -0.25, 0}, 0.1), looking_down(0.5));
  EXPECT_NEAR(find_blob(c, reddish).cy, H / 2.0 - 0.5 * H / 2.0, 2.0);
  const Blob bd = find_blob(d, reddish);
  EXPECT_NEAR(bd.cy, H / 2.0 + 0.25 * H, 2.0);
  EXPECT_NEAR(bd.radius(), 0.1 * H, 2.0);
}

TEST(RenderSphere, TwoLiveWindowsInterleaved) {
  // Each window has its own context; rendering one must not disturb the other's buffers.
  SceneRenderer left(W, H), right(W / 2, H / 2);
  left.set_scene(red_sphere({-0.5, 0, 0}, 0.2));
  right.set_scene(red_sphere({0.5, 0, 0}, 0.2));
  for (int round = 0; round < 2; ++round) {
    const Blob a = find_blob(left.render(looking_down()), reddish);
    const Blob b = find_blob(right.render(looking_down()), reddish);
    EXPECT_NEAR(a.cx, W / 2.0 - 0.5 * H / 2.0, 2.0) << round;
    EXPECT_NEAR(a.radius(), 0.2 * H / 2.0, 2.0) << round;
    EXPECT_NEAR(b.cx, W / 4.0 + 0.5 * H / 4.0, 2.0) << round;
    EXPECT_NEAR(b.radius(), 0.2 * H / 4.0, 2.0) << round;
  }
}

TEST(RenderSphere, ManySpheresWithOwnColoursAndRadii) {
  Scene s;
  Spheres sp;
  for (int i = 0; i < 3; ++i) {
    sp.centres.push_back({-0.8 + 0.8 * i, 0, 0});
    sp.radii.push_back(0.1 + 0.05 * i);
  }
  sp.colours = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  s.spheres.push_back(sp);
  const Image img = render_scene(s, looking_down(), W, H);
  const double ppm = H / 2.0;
  const Blob red = find_blob(img, [](Rgb c) { return c.r > 20 && c.g < 8 && c.b < 8; });
  const Blob green = find_blob(img, [](Rgb c) { return c.g > 20 && c.r < 8 && c.b < 8; });
  const Blob blue = find_blob(img, [](Rgb c) { return c.b > 20 && c.r < 8 && c.g < 8; });
  EXPECT_NEAR(red.cx, W / 2.0 - 0.8 * ppm, 2.0);
  EXPECT_NEAR(green.cx, W / 2.0, 2.0);
  EXPECT_NEAR(blue.cx, W / 2.0 + 0.8 * ppm, 2.0);
  EXPECT_NEAR(red.radius(), 0.10 * ppm, 2.0);
  EXPECT_NEAR(green.radius(), 0.15 * ppm, 2.0);
  EXPECT_NEAR(blue.radius(), 0.20 * ppm, 2.0);
}

TEST(RenderSphere, PngFileDecodesToTheSamePixels) {
  const Image img = render_scene(red_sphere({0.1, -0.2, 0}, 0.25), looking_down(), W, H);
  const auto path = std::filesystem::temp_directory_path() /
                    ("rj_render_sphere_" + std::to_string(::getpid()) + ".png");
  write_png(path, img);
  const Image back = read_png(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_GT(find_blob(back, reddish).count, 1000);
}
