// rj-render: an off-screen PNG image of a state file (particles as spheres), no display needed.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "io/atomic_directory.hpp"
#include "io/vtk_xml.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene_renderer.hpp"
#include "render/state_scene.hpp"
#include "state/model_state.hpp"
#include "state/paraview_export.hpp"

namespace {

constexpr const char* kTool = "rj-render";
namespace fs = std::filesystem;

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

struct Settings {
  rj::render::View view = rj::render::View::iso;
  int width = 1600, height = 1000;
  rj::render::StateColouring colouring;
  // --color not given: "side" where the file has that array, plain otherwise (a surface).
  bool colour_defaulted = true;
  rj::render::Rgb background;
  bool scale_bar = true;
  // Drawn with every frame in a plain colour, for context (the joint surface, walls, ...).
  rj::render::Scene context;
};

rj::render::Scene load(const fs::path& path, const Settings& settings) {
  const rj::vtk::PolyData state = rj::vtk::read_vtp(path);
  try {
    rj::render::StateColouring colouring = settings.colouring;
    if (settings.colour_defaulted && !state.find_point_array("side")) colouring.by = "none";
    rj::render::Scene scene = rj::render::state_scene(state, colouring);
    scene.background = settings.background;
    scene.scale_bar = settings.scale_bar;
    scene.add_geometry(settings.context);
    return scene;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

// Frames the given bounds, not the scene's own, so that every frame of a sequence is seen from
// the same camera and particles can be followed from image to image.
rj::render::Image draw(rj::render::SceneRenderer& renderer, rj::render::Scene scene,
                       const std::array<double, 6>& bounds, const Settings& settings) {
  const rj::render::Camera camera = rj::render::camera_for(
      settings.view, bounds, static_cast<double>(settings.width) / settings.height, 0.05,
      rj::render::right_strip_reserve(scene));
  if (settings.view == rj::render::View::section) {
    scene = rj::render::section(scene, rj::render::section_plane(bounds));
    if (!scene.has_geometry() && !scene.frame)
      throw std::runtime_error("the section plane through the middle of the box cuts no particle");
  }
  return renderer.render(scene, camera);
}

// The .pvd of a run: the file itself, or the only .pvd in a run directory.
fs::path find_collection(const fs::path& input) {
  if (!fs::is_directory(input)) return input;
  // The ParaView companions' collections (<run>.bonds.pvd, ...) are not the run's own.
  auto companion = [](const fs::path& p) {
    const std::string part = p.stem().extension().string();
    for (const char* name : rj::paraview::kParts)
      if (part == std::string(".") + name) return true;
    return false;
  };
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(input))
    if (e.is_regular_file() && e.path().extension() == ".pvd" && !companion(e.path()))
      found.push_back(e.path());
  if (found.size() != 1)
    throw std::runtime_error(input.string() +
                             ": expected one .pvd collection in the run directory, found " +
                             std::to_string(found.size()));
  return found[0];
}

// ParaView companions of one state (see state/paraview_export.hpp) in dir, named after the state.
fs::path export_state(const fs::path& state, const fs::path& dir, const Settings& settings) {
  const rj::Model model = rj::load_model(state);
  rj::create_folder(dir); // only once there is something to write
  const fs::path stem = dir / state.stem();
  rj::paraview::write_companions(stem, model, settings.colouring.damage_band_m);
  return stem;
}

void export_sequence(const fs::path& pvd, const std::vector<rj::vtk::CollectionEntry>& entries,
                     const fs::path& dir, const Settings& settings) {
  std::vector<rj::paraview::CompanionFrame> frames;
  for (const auto& e : entries)
    frames.push_back({e.time, export_state(pvd.parent_path() / e.file, dir, settings)});
  rj::paraview::write_companion_collections(dir / pvd.stem(), frames);
  rj::cli::info(kTool, "ParaView companions of " + std::to_string(frames.size()) +
                           " frames written to " + dir.string());
}

int render_sequence(const fs::path& input, const fs::path& out_dir, Settings settings,
                    const fs::path& export_dir) {
  const fs::path pvd = find_collection(input);
  const std::vector<rj::vtk::CollectionEntry> entries = rj::vtk::read_pvd(pvd);
  if (entries.empty()) throw std::runtime_error(pvd.string() + ": the collection has no frames");
  if (!export_dir.empty()) {
    export_sequence(pvd, entries, export_dir, settings);
    if (out_dir.empty()) return 0;
  }
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw std::runtime_error("-o " + out_dir.string() +
                             ": for a sequence this must be a directory");

  // First pass: one frame box and one colour range for the whole run, so that colours and
  // positions mean the same in every image.
  std::vector<fs::path> files;
  std::array<double, 6> bounds{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& e : entries) {
    files.push_back(pvd.parent_path() / e.file);
    const rj::render::Scene scene = load(files.back(), settings);
    const auto b = scene.bounds();
    for (int a = 0; a < 3; ++a) {
      bounds[2 * a] = std::min(bounds[2 * a], b[2 * a]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], b[2 * a + 1]);
    }
    if (scene.colour_bar) {
      lo = std::min(lo, scene.colour_bar->min);
      hi = std::max(hi, scene.colour_bar->max);
    }
  }
  if (!settings.colouring.range && hi > lo) settings.colouring.range = std::make_pair(lo, hi);

  rj::create_folder(out_dir);
  rj::render::SceneRenderer renderer(settings.width, settings.height);
  for (const fs::path& file : files) {
    const rj::render::Image image = draw(renderer, load(file, settings), bounds, settings);
    rj::render::write_png(out_dir / (file.stem().string() + ".png"), image);
  }
  rj::cli::info(kTool, std::to_string(files.size()) + " frames written to " + out_dir.string());
  return 0;
}

int body(int argc, char** argv) {
  namespace po = rj::cli::po;
  po::options_description options("Options");
  options.add_options()("state", po::value<std::string>()->required(),
                        "state file (VTK XML PolyData: particles as points with radius_m, and/or "
                        "polygons such as a joint surface), or a run's .pvd collection or run "
                        "directory for a PNG sequence")(
      "output,o", po::value<std::string>(),
      "PNG image to write; for a sequence, the directory for one PNG per frame (required "
      "unless --export-paraview is given)")("view", po::value<std::string>()->default_value("iso"),
                                            "iso, top, front or section")(
      "color", po::value<std::string>()->default_value("side"),
      "'side' (point array side: below/above the joint; by default when the file has it), "
      "'none' (plain; the default otherwise), or the name of a "
      "numeric point array (for polygons: cell array, else the point array's mean); vector "
      "arrays by magnitude. For model states also 'displacement' (|displacement_m|), 'damage' "
      "(broken bonds per particle), 'cracks' (crack discs by mode), 'joint-state' (smooth "
      "joints by state), 'joint-damage' (the joint surface by cracks per m2), "
      "'lower-wall-damage' and 'upper-wall-damage' (one wall's own surface by its cracks per m2, "
      "each crack where its bond was before the shear) and "
      "'joint-contact' (the joint surface's triangles in contact, not, or outside the part the "
      "box halves share)")(
      "damage-band", po::value<double>()->default_value(0.0),
      "joint-damage: cracks within this distance of the joint surface count, m (0: four mean "
      "particle radii)")(
      "export-paraview", po::value<std::string>(),
      "also write the state's ParaView companions (bonds, joints, cracks, walls, surface "
      ".vtp; for a run one .pvd per part) into this directory")(
      "range", po::value<std::string>(),
      "MIN,MAX of the colour map, in the array's units "
      "(default: the array's range over all frames)")(
      "width", po::value<int>()->default_value(1600), "image width, pixels")(
      "height", po::value<int>()->default_value(1000),
      "image height, pixels")("background", po::value<std::string>()->default_value("black"),
                              "black, white or #RRGGBB")("no-scale-bar", "leave out the scale bar")(
      "with", po::value<std::vector<std::string>>()->composing(),
      "another .vtp drawn in plain grey with every image, for context (e.g. the joint surface); "
      "repeatable");
  po::positional_options_description positional;
  positional.add("state", 1);
  po::variables_map vm;
  if (!rj::cli::parse(
          argc, argv, kTool,
          "rj-render STATE.vtp -o IMAGE.png | RUN.pvd|RUN_DIR -o PNG_DIR "
          "[--view iso|top|front|section] "
          "[--color side|displacement|damage|cracks|joint-state|joint-damage|joint-contact|lower-wall-damage|upper-wall-damage|ARRAY] "
          "[--width 1600 --height 1000]",
          options, &positional, vm))
    return 0;

  // Check every option before the (slow) read, so a typo costs nothing.
  Settings settings;
  settings.view = rj::render::parse_view(vm["view"].as<std::string>());
  settings.width = vm["width"].as<int>();
  settings.height = vm["height"].as<int>();
  if (settings.width < 16 || settings.height < 16 || settings.width > 16384 ||
      settings.height > 16384)
    throw std::invalid_argument("--width/--height: " + std::to_string(settings.width) + "x" +
                                std::to_string(settings.height) + " is outside 16..16384 pixels");
  settings.colouring.by = vm["color"].as<std::string>();
  settings.colour_defaulted = vm["color"].defaulted();
  if (vm.count("range")) settings.colouring.range = parse_range(vm["range"].as<std::string>());
  settings.background = parse_colour(vm["background"].as<std::string>());
  settings.scale_bar = !vm.count("no-scale-bar");
  settings.colouring.damage_band_m = vm["damage-band"].as<double>();
  if (!(settings.colouring.damage_band_m >= 0.0) ||
      !std::isfinite(settings.colouring.damage_band_m))
    throw std::invalid_argument("--damage-band: must be a distance >= 0 (m)");
  const fs::path export_dir =
      vm.count("export-paraview") ? fs::path(vm["export-paraview"].as<std::string>()) : fs::path();
  if (vm.count("export-paraview") && export_dir.empty())
    throw std::invalid_argument("--export-paraview: empty directory name");
  if (!vm.count("output") && export_dir.empty()) throw po::required_option("output");
  const fs::path output = vm.count("output") ? fs::path(vm["output"].as<std::string>()) : "";
  if (vm.count("output") && output.empty())
    throw std::invalid_argument("--output: empty file name");
  if (!export_dir.empty() && fs::exists(export_dir) && !fs::is_directory(export_dir))
    throw std::runtime_error("--export-paraview " + export_dir.string() +
                             " exists and is not a directory");
  // Fail before the read and the render, not after them.
  const fs::path output_dir = output.parent_path();
  if (!output_dir.empty() && fs::exists(output_dir) && !fs::is_directory(output_dir))
    throw std::runtime_error("cannot write " + output.string() + ": " + output_dir.string() +
                             " is not a directory");

  if (vm.count("with"))
    for (const std::string& extra : vm["with"].as<std::vector<std::string>>()) {
      const rj::vtk::PolyData data = rj::vtk::read_vtp(extra);
      try {
        settings.context.add_geometry(rj::render::state_scene(data, {"none", std::nullopt}));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(extra + ": " + e.what());
      }
    }

  const fs::path input = vm["state"].as<std::string>();
  if (fs::is_directory(input) || input.extension() == ".pvd")
    return render_sequence(input, output, settings, export_dir);
  if (!export_dir.empty()) {
    const fs::path stem = export_state(input, export_dir, settings);
    rj::cli::info(kTool, "ParaView companions written as " + stem.string() + ".*.vtp");
    if (output.empty()) return 0;
  }
  if (fs::is_directory(output))
    throw std::runtime_error("-o " + output.string() + " is a directory; give the PNG file name");
  if (!output_dir.empty() && !fs::is_directory(output_dir))
    throw std::runtime_error("cannot write " + output.string() + ": no directory " +
                             output_dir.string());
  rj::render::Scene scene = load(input, settings);
  const auto bounds = scene.bounds();
  rj::render::SceneRenderer renderer(settings.width, settings.height);
  rj::render::write_png(output, draw(renderer, std::move(scene), bounds, settings));
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  return rj::cli::run(kTool, [&] { return body(argc, argv); });
}
