// rj-import: a scanned or synthetic joint surface, conditioned and measured.
#include <iostream>
#include <sstream>

#include "common/cli.hpp"
#include "surface/surface_job.hpp"

namespace {

constexpr const char* tool = "rj-import";
constexpr const char* synopsis =
    "rj-import INPUT -o OUTPUT [--units mm|cm|m | --scale F] [--shear-azimuth DEG]\n"
    "                 [--crop LENGTH,WIDTH|max] [--sampling 0.5mm] [--report REPORT.json]\n"
    "       rj-import --synthetic planar|sawtooth|sinusoid|fractal --size LENGTH,WIDTH\n"
    "                 --resolution H [kind options] -o OUTPUT [--report REPORT.json]\n"
    "Output format from the extension: .vtp .stl .ply .obj (also .off .gltf .glb .3mf).";

namespace po = rj::cli::po;

std::pair<double, double> pair_of_lengths(const po::variables_map& vm, const std::string& option) {
  std::vector<double> v;
  try {
    v = rj::parse_quantity_list(vm[option].as<std::string>(), rj::Dimension::length);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--" + option + ": " + e.what());
  }
  if (v.size() != 2 || !(v[0] > 0) || !(v[1] > 0))
    throw std::invalid_argument("--" + option +
                                ": expected two positive lengths LENGTH,WIDTH (e.g. 100mm,50mm)");
  return {v[0], v[1]};
}

double positive(const po::variables_map& vm, const std::string& option, rj::Dimension dim) {
  const double v = rj::cli::quantity(vm, option, dim);
  if (!(v > 0)) throw std::invalid_argument("--" + option + " must be positive");
  return v;
}

po::options_description options() {
  po::options_description options("Options");
  options.add_options()("input", po::value<std::string>(),
                        "mesh file (STL, OBJ, PLY, OFF, glTF/GLB, 3MF, VTP, ...)")(
      "output,o", po::value<std::string>(),
      "conditioned surface to write")("report", po::value<std::string>(), "JSON report to write")(
      "units", po::value<std::string>(),
      "unit of the file's coordinates: mm, cm or m "
      "(default: mm, with a warning)")("scale", po::value<double>(),
                                       "metres per file unit (instead of --units)")(
      "shear-azimuth", po::value<std::string>(),
      "shear direction from the file's +x, "
      "counter-clockwise about the mean normal (default 0deg)")(
      "crop", po::value<std::string>(),
      "keep a centred rectangle LENGTH,WIDTH (lengths, e.g. 100mm,50mm), or 'max': the largest "
      "axis-aligned rectangle the surface covers (x along the shear), moved to the origin")(
      "sampling", po::value<std::string>()->default_value("0.5mm"),
      "profile sampling interval")("azimuth-step", po::value<std::string>()->default_value("15deg"),
                                   "step between directional roughness azimuths")(
      "max-overhang", po::value<std::string>()->default_value("1%"),
      "largest overhanging area fraction resolved by keeping the upper envelope")(
      "synthetic", po::value<std::string>(),
      "make a surface: planar, sawtooth, sinusoid or fractal")(
      "size", po::value<std::string>(), "synthetic: LENGTH,WIDTH (x along the shear)")(
      "resolution", po::value<std::string>(), "synthetic: mesh node spacing")(
      "angle", po::value<std::string>(), "sawtooth: asperity angle (e.g. 20deg)")(
      "wavelength", po::value<std::string>(), "sawtooth, sinusoid: wavelength along x")(
      "asymmetric", "sawtooth: a ratchet, flank facing +x at --angle, back flank vertical")(
      "amplitude", po::value<std::string>(),
      "sinusoid: amplitude")("hurst", po::value<double>(), "fractal: Hurst exponent in (0, 1]")(
      "rms", po::value<std::string>(), "fractal: rms height")(
      "seed", po::value<uint64_t>()->default_value(1), "fractal: random seed");
  return options;
}

// --synthetic KIND and the options of that kind.
rj::SyntheticSpec synthetic_spec(const po::variables_map& vm) {
  rj::SyntheticSpec s;
  s.kind = rj::synthetic_kind_from_name(vm["synthetic"].as<std::string>());
  if (!vm.count("size") || !vm.count("resolution"))
    throw po::error("--synthetic needs --size LENGTH,WIDTH and --resolution H");
  std::tie(s.length, s.width) = pair_of_lengths(vm, "size");
  s.resolution = positive(vm, "resolution", rj::Dimension::length);
  auto require = [&](const char* o) {
    if (!vm.count(o))
      throw po::error("--synthetic " + vm["synthetic"].as<std::string>() + " needs --" + o);
  };
  auto only_for = [&](const char* o, bool allowed) {
    if (vm.count(o) && !allowed)
      throw po::error(std::string("--") + o + " does not apply to --synthetic " +
                      vm["synthetic"].as<std::string>());
  };
  using K = rj::SyntheticKind;
  only_for("angle", s.kind == K::sawtooth);
  only_for("asymmetric", s.kind == K::sawtooth);
  only_for("wavelength", s.kind == K::sawtooth || s.kind == K::sinusoid);
  only_for("amplitude", s.kind == K::sinusoid);
  only_for("hurst", s.kind == K::fractal);
  only_for("rms", s.kind == K::fractal);
  if (s.kind == K::sawtooth) {
    require("angle");
    require("wavelength");
    s.angle = rj::cli::quantity(vm, "angle", rj::Dimension::angle);
    s.wavelength = positive(vm, "wavelength", rj::Dimension::length);
    s.asymmetric = vm.count("asymmetric") > 0;
  } else if (s.kind == K::sinusoid) {
    require("amplitude");
    require("wavelength");
    s.amplitude = rj::cli::quantity(vm, "amplitude", rj::Dimension::length);
    s.wavelength = positive(vm, "wavelength", rj::Dimension::length);
  } else if (s.kind == K::fractal) {
    require("hurst");
    require("rms");
    s.hurst = vm["hurst"].as<double>();
    s.rms = positive(vm, "rms", rj::Dimension::length);
    s.seed = vm["seed"].as<uint64_t>();
  }
  return s;
}

// INPUT and how to read its coordinates.
void file_input(const po::variables_map& vm, rj::SurfaceJob& job) {
  job.input = vm["input"].as<std::string>();
  if (vm.count("units") && vm.count("scale")) throw po::error("give --units or --scale, not both");
  if (vm.count("units")) {
    const std::string u = vm["units"].as<std::string>();
    if (u == "mm")
      job.scale = 1e-3;
    else if (u == "cm")
      job.scale = 1e-2;
    else if (u == "m")
      job.scale = 1.0;
    else
      throw po::error("--units: '" + u + "' is not one of mm, cm, m");
  }
  if (vm.count("scale")) job.scale = vm["scale"].as<double>();
  if (vm.count("shear-azimuth"))
    job.shear_azimuth = rj::cli::quantity(vm, "shear-azimuth", rj::Dimension::angle);
}

// One line of what the surface measures.
std::string measured(const rj::SurfaceMetrics& m) {
  std::ostringstream s;
  s.precision(4);
  s << m.triangles << " triangles, " << m.extent_m.x() * 1e3 << " x " << m.extent_m.y() * 1e3
    << " mm; Z2 " << m.profiles.z2_x << " (x) " << m.profiles.z2_y << " (y), JRC " << m.jrc_x.jrc
    << " (x) " << m.jrc_y.jrc << " (y), Rq " << m.profiles.rq_m * 1e3 << " mm at "
    << m.sampling_interval_m * 1e3 << " mm sampling";
  if (!m.directional.empty())
    s << "; theta*max/(C+1) along +x "
      << m.directional.front().theta_max_over_c_plus_1 * 57.29577951308232 << " deg";
  return s.str();
}

int body(int argc, char** argv) {
  po::options_description opts = options();
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!rj::cli::parse(argc, argv, tool, synopsis, opts, &positional, vm)) return 0;

  rj::SurfaceJob job;
  const bool synthetic = vm.count("synthetic") > 0;
  if (synthetic == (vm.count("input") > 0))
    throw po::error(synthetic ? "give either INPUT or --synthetic, not both"
                              : "no INPUT file and no --synthetic KIND");
  if (!vm.count("output") && !vm.count("report"))
    throw po::error("nothing to write: give -o OUTPUT and/or --report REPORT.json");
  if (vm.count("output")) job.output = vm["output"].as<std::string>();
  if (vm.count("report")) job.report = vm["report"].as<std::string>();
  job.sampling = positive(vm, "sampling", rj::Dimension::length);
  job.azimuth_step = positive(vm, "azimuth-step", rj::Dimension::angle);
  job.max_overhang_fraction = rj::cli::quantity(vm, "max-overhang", rj::Dimension::dimensionless);
  if (vm.count("crop")) {
    if (vm["crop"].as<std::string>() == "max")
      job.crop_max = true;
    else
      job.crop = pair_of_lengths(vm, "crop");
  }

  const char* kind_options[] = {"size",       "resolution", "angle", "wavelength",
                                "asymmetric", "amplitude",  "hurst", "rms"};
  if (synthetic) {
    for (const char* o : {"units", "scale", "shear-azimuth"})
      if (vm.count(o))
        throw po::error(std::string("--") + o + " applies to an INPUT file, not to --synthetic");
    job.synthetic = synthetic_spec(vm);
  } else {
    for (const char* o : kind_options)
      if (vm.count(o)) throw po::error(std::string("--") + o + " applies to --synthetic only");
    file_input(vm, job);
  }

  const rj::SurfaceResult r =
      rj::run_surface_job(job, [](const std::string& w) { rj::cli::info(tool, "warning: " + w); });
  rj::cli::info(tool, measured(r.metrics));
  std::ostringstream covers;
  covers.precision(4);
  covers << "largest covered rectangle " << r.covered.length * 1e3 << " x " << r.covered.width * 1e3
         << " mm centred at (" << r.covered.centre_x * 1e3 << ", " << r.covered.centre_y * 1e3
         << ") mm";
  rj::cli::info(tool, covers.str());
  if (!job.output.empty()) rj::cli::info(tool, "wrote " + job.output.string());
  if (!job.report.empty()) rj::cli::info(tool, "wrote " + job.report.string());
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  const rj::cli::OptionNames options = {{"kind", "--synthetic"},
                                        {"length", "--size"},
                                        {"width", "--size"},
                                        {"resolution", "--resolution"},
                                        {"angle", "--angle"},
                                        {"wavelength", "--wavelength"},
                                        {"amplitude", "--amplitude"},
                                        {"hurst", "--hurst"},
                                        {"rms", "--rms"},
                                        {"crop", "--crop"},
                                        {"sampling", "--sampling"},
                                        {"scale", "--scale"}};
  return rj::cli::run(
      tool, [&] { return body(argc, argv); }, options);
}
