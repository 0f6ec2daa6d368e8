// rj-render-bench: seconds per frame for N sphere impostors off-screen, as one JSON line.
// The first frame (shader compilation, buffer upload) is reported apart from the steady ones.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "common/cli.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/scene_renderer.hpp"

namespace {

constexpr const char* kTool = "rj-render-bench";

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A jittered lattice of touching-ish particles shaped like a shear box (2 : 1 : 1 with layers),
// radii spread by ±20 % as in a DEM specimen, coloured by height like a displacement field.
rj::render::Scene specimen(int count, unsigned seed) {
  using namespace rj::render;
  const int nz = std::max(1, static_cast<int>(std::cbrt(count / 4.0)));
  const int ny = nz, nx = std::max(1, (count + ny * nz - 1) / (ny * nz));
  const double spacing = 1e-3;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.1 * spacing, 0.1 * spacing);
  std::uniform_real_distribution<double> size(0.4 * spacing, 0.6 * spacing);
  Spheres s;
  s.centres.reserve(count);
  for (int i = 0; i < count; ++i) {
    const int ix = i % nx, iy = (i / nx) % ny, iz = i / (nx * ny);
    s.centres.push_back(
        {ix * spacing + jitter(rng), iy * spacing + jitter(rng), iz * spacing + jitter(rng)});
    s.radii.push_back(size(rng));
  }
  std::vector<double> z(count);
  for (int i = 0; i < count; ++i) z[i] = s.centres[i][2];
  const auto [lo, hi] = finite_range(z);
  s.colours = map_values(z, Colormap::sequential(), lo, hi);
  Scene scene;
  scene.spheres.push_back(std::move(s));
  scene.colour_bar = ColourBar{"height_m", Colormap::sequential(), lo, hi};
  scene.scale_bar = true;
  return scene;
}

int body(int argc, char** argv) {
  namespace po = rj::cli::po;
  po::options_description options("Options");
  options.add_options()("spheres", po::value<int>()->default_value(100000), "number of spheres")(
      "width", po::value<int>()->default_value(800), "image width, pixels")(
      "height", po::value<int>()->default_value(600), "image height, pixels")(
      "frames", po::value<int>()->default_value(7), "steady frames to time after the first")(
      "seed", po::value<unsigned>()->default_value(1),
      "random seed of the particle layout")("bare", "spheres only: no colour bar and no scale bar");
  po::variables_map vm;
  if (!rj::cli::parse(argc, argv, kTool,
                      "rj-render-bench [--spheres 100000] [--width 800 --height 600] [--frames 7]",
                      options, nullptr, vm))
    return 0;
  const int n = vm["spheres"].as<int>();
  const int width = vm["width"].as<int>(), height = vm["height"].as<int>();
  const int frames = vm["frames"].as<int>();
  if (n < 1) throw std::invalid_argument("--spheres must be at least 1");
  if (frames < 1) throw std::invalid_argument("--frames must be at least 1");

  auto t0 = Clock::now();
  rj::render::Scene scene = specimen(n, vm["seed"].as<unsigned>());
  if (vm.count("bare")) {
    scene.colour_bar.reset();
    scene.scale_bar = false;
  }
  const double build_s = seconds_since(t0);

  const double aspect = static_cast<double>(width) / height;
  const auto bounds = scene.bounds();
  rj::render::SceneRenderer renderer(width, height);
  t0 = Clock::now();
  renderer.set_scene(scene);
  rj::render::Image image = renderer.render(rj::render::camera_for(
      rj::render::View::iso, bounds, aspect, 0.05, rj::render::right_strip_reserve(scene)));
  const double first_s = seconds_since(t0);

  // Steady frames: the same particles from views turning about z, so every frame redraws
  // every sphere (no cached image), read back into memory as rj-render does.
  std::vector<double> view_s, update_s;
  for (int f = 0; f < frames; ++f) {
    rj::render::Camera cam = rj::render::camera_for(rj::render::View::iso, bounds, aspect, 0.05,
                                                    rj::render::right_strip_reserve(scene));
    const double a = 0.05 * (f + 1);
    const double dx = cam.position[0] - cam.focal_point[0],
                 dy = cam.position[1] - cam.focal_point[1];
    cam.position[0] = cam.focal_point[0] + std::cos(a) * dx - std::sin(a) * dy;
    cam.position[1] = cam.focal_point[1] + std::sin(a) * dx + std::cos(a) * dy;
    t0 = Clock::now();
    image = renderer.render(cam);
    view_s.push_back(seconds_since(t0));
  }
  // Frames of a sequence: new particle data every frame (upload included).
  for (int f = 0; f < frames; ++f) {
    t0 = Clock::now();
    image =
        renderer.render(scene, rj::render::camera_for(rj::render::View::iso, bounds, aspect, 0.05,
                                                      rj::render::right_strip_reserve(scene)));
    update_s.push_back(seconds_since(t0));
  }
  // A frame that drew nothing would time nothing: check that spheres reached the image.
  size_t lit = 0;
  for (size_t i = 0; i < image.rgb.size(); i += 3)
    lit += image.rgb[i] | image.rgb[i + 1] | image.rgb[i + 2] ? 1 : 0;
  if (lit < image.rgb.size() / 3 / 20) throw std::runtime_error("the benchmark image is empty");

  std::printf("{\"spheres\": %d, \"width\": %d, \"height\": %d, \"frames\": %d, "
              "\"scene_build_s\": %.4f, \"first_frame_s\": %.4f, \"frame_median_s\": %.4f, "
              "\"frame_min_s\": %.4f, \"frame_max_s\": %.4f, \"new_data_frame_median_s\": %.4f}\n",
              n, width, height, frames, build_s, first_s, median(view_s),
              *std::min_element(view_s.begin(), view_s.end()),
              *std::max_element(view_s.begin(), view_s.end()), median(update_s));
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  return rj::cli::run(kTool, [&] { return body(argc, argv); });
}
