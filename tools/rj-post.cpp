// rj-post: the report of a direct shear test series: envelope fits (Mohr-Coulomb, Patton,
// Barton) to the mean peak of each normal stress, Barton's strength from the surface's Z2 and
// Grasselli's from its theta*max/(C+1), curves and envelope as PNG charts, damage maps of the
// final states, summary.json/csv, strength.csv and report.html.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "io/atomic_directory.hpp"
#include "post/report.hpp"
#include "post/run_series.hpp"
#include "render/post_figures.hpp"

namespace {

constexpr const char* kTool = "rj-post";
namespace fs = std::filesystem;

// rj-post replaces a folder only when it is empty or an earlier report.
bool replaceable_report(const fs::path& dir) {
  return fs::is_empty(dir) || fs::exists(dir / "report.html");
}

int body(int argc, char** argv) {
  namespace po = rj::cli::po;
  po::options_description options("Options");
  options.add_options()("runs", po::value<std::vector<std::string>>()->composing(),
                        "run directories (curve.csv, summary.json, optional final.vtp) or series "
                        "directories (series.csv and its runs), as rj-shear writes them")(
      "output,o", po::value<std::string>()->required(),
      "report directory (created): report.html, summary.json, summary.csv, fits.csv, PNGs")(
      "jcs", po::value<std::string>(),
      "joint wall compressive strength for Barton's criterion, stress (Pa; kPa, MPa, GPa), e.g. "
      "142.5MPa; without it the Barton fit is skipped")(
      "basic-friction", po::value<std::string>(),
      "basic friction angle phi_b, angle (deg by default; deg, rad), e.g. 30deg: separates i "
      "from Patton's phi_b + i and enters Barton's criterion")(
      "surface", po::value<std::string>(),
      "rj-import --report JSON of the joint surface: JRC from its Z2 along the shear "
      "(Tse & Cruden) and Barton's strength with it (needs --jcs and --basic-friction), and "
      "Grasselli's strength from its A0, theta*max and C along the shear (needs --tensile and "
      "--basic-friction)")(
      "tensile", po::value<std::string>(),
      "tensile strength sigma_t of the intact rock for Grasselli's criterion, stress (Pa; kPa, "
      "MPa, GPa), e.g. 41MPa")(
      "schistosity", po::value<std::string>()->default_value("0"),
      "Grasselli's alpha, the angle between the rock's schistosity and the joint's normal, "
      "angle (deg by default; deg, rad): 0 for an isotropic rock")(
      "material", po::value<std::string>(),
      "material file (rj-calibrate's): supplies what is not given above, JCS from the UCS its "
      "seeds reached, phi_b from its smooth joint's friction, sigma_t from its tensile "
      "calibration")("width", po::value<int>()->default_value(1000), "chart width, pixels")(
      "height", po::value<int>()->default_value(650), "chart height, pixels");
  po::positional_options_description positional;
  positional.add("runs", -1);
  po::variables_map vm;
  if (!rj::cli::parse(argc, argv, kTool,
                      "rj-post RUN_DIR|SERIES_DIR... [--jcs 142.5MPa] [--basic-friction 30deg] "
                      "[--tensile 41MPa] [--material MATERIAL.ini] "
                      "[--surface SURFACE_REPORT.json] -o REPORT_DIR",
                      options, &positional, vm))
    return 0;

  // Options first, then every input read and checked, then the figures drawn in memory: any
  // mistake fails before a file is written.
  rj::post::PostOptions post;
  if (vm.count("jcs")) {
    post.jcs_pa = rj::cli::quantity(vm, "jcs", rj::Dimension::stress);
    if (!(*post.jcs_pa > 0)) throw std::invalid_argument("--jcs: must be positive");
  }
  if (vm.count("basic-friction")) {
    post.basic_friction = rj::cli::quantity(vm, "basic-friction", rj::Dimension::angle);
    if (!(*post.basic_friction >= 0 && *post.basic_friction < std::numbers::pi / 2))
      throw std::invalid_argument("--basic-friction: must lie in [0, 90) degrees");
  }
  if (vm.count("tensile")) {
    post.tensile_pa = rj::cli::quantity(vm, "tensile", rj::Dimension::stress);
    if (!(*post.tensile_pa > 0)) throw std::invalid_argument("--tensile: must be positive");
  }
  post.schistosity = rj::cli::quantity(vm, "schistosity", rj::Dimension::angle);
  if (!(std::abs(post.schistosity) <= std::numbers::pi / 2))
    throw std::invalid_argument("--schistosity: must lie in [-90, 90] degrees");
  if (vm.count("surface")) post.surface_report = vm["surface"].as<std::string>();
  if (vm.count("material")) post.material = vm["material"].as<std::string>();
  rj::render::PostFigureOptions figure_options;
  figure_options.chart_width = vm["width"].as<int>();
  figure_options.chart_height = vm["height"].as<int>();
  if (figure_options.chart_width < 200 || figure_options.chart_height < 150 ||
      figure_options.chart_width > 8192 || figure_options.chart_height > 8192)
    throw std::invalid_argument("--width/--height: outside 200..8192 x 150..8192 pixels");
  const fs::path out_dir = vm["output"].as<std::string>();
  if (out_dir.empty()) throw std::invalid_argument("--output: empty directory name");
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw std::runtime_error("-o " + out_dir.string() + ": exists and is not a directory");
  if (fs::is_directory(out_dir) && !replaceable_report(out_dir))
    throw std::runtime_error(
        "-o " + out_dir.string() +
        ": holds files and no report.html; give a new or an earlier report's folder");
  if (!vm.count("runs"))
    throw std::invalid_argument("no run or series directory given (see rj-post --help)");

  std::vector<fs::path> inputs;
  for (const std::string& s : vm["runs"].as<std::vector<std::string>>()) inputs.emplace_back(s);
  const auto warn = [](const std::string& m) { rj::cli::info(kTool, "warning: " + m); };
  std::vector<rj::post::Run> runs = rj::post::read_inputs(inputs, warn);
  const rj::post::Analysis analysis = rj::post::analyse(std::move(runs), post);
  for (const std::string& note : analysis.notes) rj::cli::info(kTool, "note: " + note);
  const std::vector<rj::render::DrawnFigure> drawn =
      rj::render::draw_post_figures(analysis, figure_options, warn);

  // The report appears whole or not at all, and replaces a previous report (never another
  // folder), so no stale figure of an earlier series stays beside the new ones.
  size_t figure_count = 0;
  rj::write_directory_atomic(
      out_dir,
      [&](const fs::path& staging) {
        const std::vector<rj::post::Figure> figures = rj::render::write_figures(staging, drawn);
        rj::post::write_report(staging, analysis, figures);
        figure_count = figures.size();
      },
      replaceable_report);
  rj::cli::info(kTool, std::to_string(analysis.runs.size()) + " runs, " +
                           std::to_string(figure_count) + " figures; report in " +
                           (out_dir / "report.html").string());
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  return rj::cli::run(kTool, [&] { return body(argc, argv); });
}
