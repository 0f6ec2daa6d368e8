// rj-render: an off-screen PNG image of a state file (particles as spheres), no display needed.
#include <iostream>
#include <string>

#include "common/cli.hpp"
#include "io/vtk_xml.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene_renderer.hpp"
#include "render/state_scene.hpp"

namespace {

constexpr const char* kTool = "rj-render";

rj::render::Rgb parse_colour(const std::string& text) {
  if (text == "black") return {0, 0, 0};
  if (text == "white") return {255, 255, 255};
  auto hex = [&](size_t i) {
    return static_cast<uint8_t>(std::stoi(text.substr(i, 2), nullptr, 16));
  };
  const size_t start = !text.empty() && text[0] == '#' ? 1 : 0;
  if (text.size() == start + 6 &&
      text.find_first_not_of("0123456789abcdefABCDEF", start) == std::string::npos)
    return {hex(start), hex(start + 2), hex(start + 4)};
  throw std::invalid_argument("--background: '" + text + "' is not black, white or #RRGGBB");
}

std::pair<double, double> parse_range(const std::string& text) {
  const size_t comma = text.find(',');
  try {
    if (comma != std::string::npos) {
      size_t used1 = 0, used2 = 0;
      const double lo = std::stod(text.substr(0, comma), &used1);
      const double hi = std::stod(text.substr(comma + 1), &used2);
      if (used1 == comma && used2 == text.size() - comma - 1 && hi > lo) return {lo, hi};
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("--range: '" + text + "' is not MIN,MAX with MIN < MAX");
}

int body(int argc, char** argv) {
  namespace po = rj::cli::po;
  po::options_description options("Options");
  options.add_options()("state", po::value<std::string>()->required(),
                        "state file (VTK XML PolyData, particles as points with radius_m)")(
      "output,o", po::value<std::string>()->required(), "PNG image to write")(
      "view", po::value<std::string>()->default_value("iso"), "iso, top, front or section")(
      "color", po::value<std::string>()->default_value("side"),
      "'side' (point array side: below/above the joint) or any numeric point array name; "
      "vector arrays by magnitude")("range", po::value<std::string>(),
                                    "MIN,MAX of the colour map, in the array's units "
                                    "(default: the array's range)")(
      "width", po::value<int>()->default_value(1600), "image width, pixels")(
      "height", po::value<int>()->default_value(1000),
      "image height, pixels")("background", po::value<std::string>()->default_value("black"),
                              "black, white or #RRGGBB")("no-scale-bar", "leave out the scale bar");
  po::positional_options_description positional;
  positional.add("state", 1);
  po::variables_map vm;
  if (!rj::cli::parse(argc, argv, kTool,
                      "rj-render STATE.vtp -o IMAGE.png [--view iso|top|front|section] "
                      "[--color side|ARRAY] [--width 1600 --height 1000]",
                      options, &positional, vm))
    return 0;

  // Check every option before the (slow) read, so a typo costs nothing.
  const rj::render::View view = rj::render::parse_view(vm["view"].as<std::string>());
  const int width = vm["width"].as<int>(), height = vm["height"].as<int>();
  if (width < 16 || height < 16 || width > 16384 || height > 16384)
    throw std::invalid_argument("--width/--height: " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 16..16384 pixels");
  rj::render::ParticleColouring colouring;
  colouring.by = vm["color"].as<std::string>();
  if (vm.count("range")) colouring.range = parse_range(vm["range"].as<std::string>());
  const rj::render::Rgb background = parse_colour(vm["background"].as<std::string>());
  const std::string output = vm["output"].as<std::string>();
  if (output.empty()) throw std::invalid_argument("--output: empty file name");

  const std::string state_path = vm["state"].as<std::string>();
  const rj::vtk::PolyData state = rj::vtk::read_vtp(state_path);
  rj::render::Scene scene;
  try {
    scene = rj::render::particle_scene(state, colouring);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(state_path + ": " + e.what());
  }
  scene.background = background;
  scene.scale_bar = !vm.count("no-scale-bar");

  const auto bounds = scene.bounds();
  const rj::render::Camera camera =
      rj::render::camera_for(view, bounds, static_cast<double>(width) / height, 0.05,
                             scene.colour_bar ? rj::render::kColourBarReserve : 0.0);
  if (view == rj::render::View::section)
    scene = rj::render::section(scene, rj::render::section_plane(bounds));
  if (scene.spheres.empty() && scene.meshes.empty() && scene.discs.empty() && scene.lines.empty())
    throw std::runtime_error("the section plane cuts no particle");

  const rj::render::Image image = rj::render::render_scene(scene, camera, width, height);
  rj::render::write_png(output, image);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  return rj::cli::run(kTool, [&] { return body(argc, argv); });
}
