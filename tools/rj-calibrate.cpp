// rj-calibrate: tunes a material file's micro-properties until simulated UCS and Brazilian
// tests match lab values; with --test it runs one lab test on a specimen file instead.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <omp.h>
#include <sstream>

#include "common/cli.hpp"
#include "io/atomic_file.hpp"
#include "io/material_file.hpp"
#include "io/model_state.hpp"
#include "procedure/calibration.hpp"

namespace {

std::string specimen_json(const rj::SpecimenSpec& s, const rj::SpecimenReport& r) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "{\"shape\": \"%s\", \"size_m\": [%.9g, %.9g, %.9g], \"rmin_m\": %.9g, \"ratio\": %.6g, "
      "\"seed\": %lu, \"particles\": %zu, \"particles_across_diameter\": %.2f, "
      "\"porosity\": %.6f, \"bonds\": %zu}",
      rj::shape_name(s.shape), s.size.x(), s.size.y(), s.size.z(), s.rmin, s.ratio,
      static_cast<unsigned long>(s.seed), r.particles, s.size.x() / (s.rmin * (1.0 + s.ratio)),
      r.porosity, r.bonds);
  return buf;
}

} // namespace

int main(int argc, char** argv) {
  return rj::cli::run("rj-calibrate", [&] {
    namespace po = rj::cli::po;
    po::options_description opts("rj-calibrate options");
    opts.add_options()("material", po::value<std::string>(), "starting material file (INI)")(
        "target-ucs", po::value<std::string>(), "lab UCS (stress)")(
        "target-young", po::value<std::string>(), "lab Young's modulus (stress)")(
        "target-poisson", po::value<double>(), "lab Poisson's ratio")(
        "target-tensile", po::value<std::string>(), "lab Brazilian tensile strength (stress)")(
        "tolerance", po::value<std::string>()->default_value("1%"),
        "relative tolerance on every target")("max-iterations", po::value<int>()->default_value(10),
                                              "most calibration iterations")(
        "diameter", po::value<std::string>()->default_value("10mm"),
        "UCS cylinder diameter (H = 2D)")("rmin", po::value<std::string>()->default_value("0.4mm"),
                                          "smallest particle radius")(
        "ratio", po::value<double>()->default_value(1.66), "largest / smallest radius")(
        "seed", po::value<unsigned long>()->default_value(1), "random seed of the specimens")(
        "strain-per-step", po::value<double>()->default_value(2.5e-7),
        "platen strain per time step (halving it changes the UCS by 1.4%)")(
        "disc-strain-per-step", po::value<double>()->default_value(1.25e-7),
        "Brazilian jaws' closure per time step over the diameter (halving it changes the "
        "granite disc's peak by 2.4%)")(
        "disc-diameter", po::value<std::string>(),
        "Brazilian disc diameter (thickness D/2; default: the cylinder's, or 18 particles "
        "across if that is wider)")(
        "jaw-radius-ratio", po::value<double>()->default_value(1.5),
        "Brazilian jaws' radius over the disc's (ISRM: 1.5; 0: flat platens)")(
        "jaw-stiffness", po::value<double>()->default_value(1.0),
        "Brazilian jaws' contact stiffness over a particle's (below 1: a soft bearing strip)")(
        "jaw-zone", po::value<double>()->default_value(0.1),
        "Brazilian: bonds within this depth of either jaw, as a fraction of the diameter, do "
        "not break (0: all can)")(
        "crack-hold", po::value<int>()->default_value(500),
        "Brazilian: the platens stop whenever a bond breaks until none has for this many "
        "steps (0: never)")("test", po::value<std::string>(),
                            "run one test instead: ucs or brazilian (needs --specimen)")(
        "specimen", po::value<std::string>(), "specimen file for --test")(
        "csv", po::value<std::string>(), "stress-strain curve of --test")(
        "threads", po::value<int>()->default_value(0), "OpenMP threads (0: default)")(
        "output,o", po::value<std::string>(), "calibrated material file")(
        "report", po::value<std::string>(), "JSON report")("quiet,q", "no progress on stderr");
    po::variables_map vm;
    if (!rj::cli::parse(
            argc, argv, "rj-calibrate",
            "rj-calibrate --material START.ini --target-ucs 142.5MPa --target-young 48.4GPa "
            "--target-poisson 0.25 [--target-tensile T] [--tolerance 1%] "
            "[--max-iterations 10] -o CALIBRATED.ini --report CAL.json\n"
            "rj-calibrate --test ucs|brazilian --specimen S.vtp [--csv CURVE.csv]",
            opts, nullptr, vm))
      return 0;
    rj::cli::require_output_dir(vm, "output");
    rj::cli::require_output_dir(vm, "report");
    rj::cli::require_output_dir(vm, "csv");
    const int threads = vm["threads"].as<int>();
    if (threads < 0) throw std::invalid_argument("--threads must not be negative");
    if (threads > 0) omp_set_num_threads(threads);
    const bool quiet = vm.count("quiet") > 0;
    const rj::Progress progress = [&](const std::string& s) {
      if (!quiet) rj::cli::info("rj-calibrate", s);
    };
    rj::CompressionTestSpec test;
    test.strain_per_step = vm["strain-per-step"].as<double>();
    if (!(test.strain_per_step > 0.0 && test.strain_per_step < 1e-3))
      throw std::invalid_argument("--strain-per-step must lie in (0, 1e-3)");
    test.disc_strain_per_step = vm["disc-strain-per-step"].as<double>();
    if (!(test.disc_strain_per_step > 0.0 && test.disc_strain_per_step < 1e-3))
      throw std::invalid_argument("--disc-strain-per-step must lie in (0, 1e-3)");
    test.jaw_radius_ratio = vm["jaw-radius-ratio"].as<double>();
    if (!(test.jaw_radius_ratio == 0.0 ||
          (test.jaw_radius_ratio >= 1.0 && test.jaw_radius_ratio <= 100.0)))
      throw std::invalid_argument("--jaw-radius-ratio must be 0 (flat platens) or in [1, 100]");
    test.jaw_stiffness_factor = vm["jaw-stiffness"].as<double>();
    if (!(test.jaw_stiffness_factor > 0.0 && test.jaw_stiffness_factor <= 10.0))
      throw std::invalid_argument("--jaw-stiffness must lie in (0, 10]");
    test.jaw_zone_depth = vm["jaw-zone"].as<double>();
    if (!(test.jaw_zone_depth >= 0.0 && test.jaw_zone_depth < 0.4))
      throw std::invalid_argument("--jaw-zone must lie in [0, 0.4)");
    test.crack_hold_steps = vm["crack-hold"].as<int>();
    if (test.crack_hold_steps < 0) throw std::invalid_argument("--crack-hold must not be negative");

    if (vm.count("test")) {
      const std::string kind = vm["test"].as<std::string>();
      if (!vm.count("specimen")) throw std::invalid_argument("--test needs --specimen");
      const rj::Model m = rj::load_model(vm["specimen"].as<std::string>());
      char json[512];
      std::string csv;
      bool split = true;
      if (kind == "ucs") {
        const rj::UcsResult r = rj::run_ucs(m, test, progress);
        std::snprintf(
            json, sizeof json,
            "{\"test\": \"ucs\", \"ucs_pa\": %.6g, \"young_secant_pa\": %.6g, "
            "\"young_tangent_pa\": %.6g, \"poisson\": %.4f, \"peak_strain\": %.6g, "
            "\"tensile_cracks_at_peak\": %zu, \"shear_cracks_at_peak\": %zu, \"steps\": %ld}\n",
            r.ucs, r.young_secant, r.young_tangent, r.poisson, r.peak_strain,
            r.tensile_cracks_at_peak, r.shear_cracks_at_peak, static_cast<long>(r.steps));
        csv = rj::curve_csv(r.curve);
      } else if (kind == "brazilian") {
        const rj::BrazilianResult r = rj::run_brazilian(m, test, progress);
        split = r.split;
        std::snprintf(json, sizeof json,
                      "{\"test\": \"brazilian\", \"tensile_pa\": %.6g, \"peak_force_n\": %.6g, "
                      "\"peak_strain\": %.6g, \"diameter_m\": %.6g, \"thickness_m\": %.6g, "
                      "\"cracks_at_peak\": %zu, \"cracks_at_end\": %zu, \"split\": %s, "
                      "\"steps\": %ld, \"held_steps\": %ld}\n",
                      r.tensile_strength, r.peak_force, r.peak_strain, r.diameter, r.thickness,
                      r.cracks_at_peak, r.cracks_at_end, r.split ? "true" : "false",
                      static_cast<long>(r.steps), static_cast<long>(r.held_steps));
        csv = rj::curve_csv(r.curve);
      } else {
        throw std::invalid_argument("--test must be ucs or brazilian, not '" + kind + "'");
      }
      if (vm.count("csv")) rj::write_file_atomic(vm["csv"].as<std::string>(), csv);
      if (vm.count("report"))
        rj::write_file_atomic(vm["report"].as<std::string>(), json);
      else
        std::fputs(json, stdout);
      if (!split) {
        rj::cli::info("rj-calibrate",
                      "the disc did not split through its centre: the jaws crushed its rim up to "
                      "the maximum strain, so its peak force is only a lower bound of the "
                      "tensile strength");
        return 3;
      }
      return 0;
    }

    for (const char* k :
         {"material", "target-ucs", "target-young", "target-poisson", "output", "report"})
      if (!vm.count(k)) throw std::invalid_argument(std::string("--") + k + " is required");
    const rj::MaterialFile start = rj::read_material_file(vm["material"].as<std::string>());
    rj::CalibrationSpec spec;
    spec.targets.ucs = rj::cli::quantity(vm, "target-ucs", rj::Dimension::stress);
    spec.targets.young = rj::cli::quantity(vm, "target-young", rj::Dimension::stress);
    spec.targets.poisson = vm["target-poisson"].as<double>();
    if (vm.count("target-tensile"))
      spec.targets.tensile = rj::cli::quantity(vm, "target-tensile", rj::Dimension::stress);
    spec.tolerance = rj::cli::quantity(vm, "tolerance", rj::Dimension::dimensionless);
    spec.max_iterations = vm["max-iterations"].as<int>();
    spec.test = test;
    rj::check_targets(spec.targets);
    if (!(spec.tolerance > 0.0 && spec.tolerance < 1.0))
      throw std::invalid_argument("--tolerance must lie in (0, 100%)");
    if (spec.max_iterations < 1) throw std::invalid_argument("--max-iterations must be at least 1");

    rj::SpecimenSpec cyl;
    cyl.shape = rj::SpecimenShape::cylinder;
    const double d = rj::cli::quantity(vm, "diameter", rj::Dimension::length);
    cyl.size = rj::Vec3(d, d, 2.0 * d);
    cyl.rmin = rj::cli::quantity(vm, "rmin", rj::Dimension::length);
    cyl.ratio = vm["ratio"].as<double>();
    cyl.seed = vm["seed"].as<unsigned long>();
    cyl.porosity = start.porosity;
    cyl.isotropic_stress = start.isotropic_stress;
    cyl.bond_gap = start.bond_gap_ratio;
    rj::SpecimenReport cyl_report;
    const rj::Model cylinder = rj::make_specimen(start.material, cyl, &cyl_report, progress);
    rj::SpecimenSpec dsc = cyl;
    dsc.shape = rj::SpecimenShape::disc;
    // A disc of few grains across is crushed at the jaws before it splits (docs/calibration.md).
    const double across = 18.0 * cyl.rmin * (1.0 + cyl.ratio);
    const double dd = vm.count("disc-diameter")
                          ? rj::cli::quantity(vm, "disc-diameter", rj::Dimension::length)
                          : std::max(d, across);
    if (!(dd > 0.0)) throw std::invalid_argument("--disc-diameter must be positive");
    dsc.size = rj::Vec3(dd, 0.5 * dd, dd);
    rj::Model disc;
    rj::SpecimenReport disc_report;
    if (spec.targets.tensile) disc = rj::make_specimen(start.material, dsc, &disc_report, progress);

    std::printf("%4s %12s %8s %12s %12s | %12s %12s %8s %12s %8s\n", "iter", "Ec=Eb_Pa", "kappa",
                "sigma_c_Pa", "tau_c_Pa", "UCS_Pa", "E_Pa", "nu", "sigma_t_Pa", "error");
    std::fflush(stdout);
    const rj::CalibrationResult r = rj::calibrate(
        start, cylinder, spec.targets.tensile ? &disc : nullptr, spec,
        [&](const rj::CalibrationRow& row) {
          std::printf("%4d %12.5g %8.4f %12.5g %12.5g | %12.5g %12.5g %8.4f %12.5g %7.2f%%\n",
                      row.iteration, row.modulus, row.stiffness_ratio, row.tensile_mean,
                      row.shear_mean, row.ucs, row.young, row.poisson, row.tensile,
                      100.0 * row.worst_error);
          std::fflush(stdout);
        },
        {});
    std::ostringstream json;
    json.precision(9);
    json << "{\"targets\": {\"ucs_pa\": " << spec.targets.ucs
         << ", \"young_pa\": " << spec.targets.young << ", \"poisson\": " << spec.targets.poisson
         << ", \"tensile_pa\": ";
    if (spec.targets.tensile)
      json << *spec.targets.tensile;
    else
      json << "null";
    json << "}, \"tolerance\": " << spec.tolerance
         << ", \"converged\": " << (r.converged ? "true" : "false") << ", \"message\": \""
         << r.message << "\", \"achieved\": {\"ucs_pa\": " << r.best_row.ucs
         << ", \"young_pa\": " << r.best_row.young << ", \"poisson\": " << r.best_row.poisson
         << ", \"tensile_pa\": ";
    if (spec.targets.tensile)
      json << r.best_row.tensile;
    else
      json << "null";
    json << "}, \"best_iteration\": " << r.best_row.iteration << ", \"iterations\": [";
    for (size_t k = 0; k < r.rows.size(); ++k) {
      const rj::CalibrationRow& row = r.rows[k];
      json << (k ? ", " : "") << "{\"iteration\": " << row.iteration
           << ", \"modulus_pa\": " << row.modulus
           << ", \"stiffness_ratio\": " << row.stiffness_ratio
           << ", \"tensile_mean_pa\": " << row.tensile_mean
           << ", \"shear_mean_pa\": " << row.shear_mean << ", \"ucs_pa\": " << row.ucs
           << ", \"young_pa\": " << row.young << ", \"poisson\": " << row.poisson
           << ", \"tensile_pa\": " << row.tensile << ", \"worst_error\": " << row.worst_error
           << "}";
    }
    json << "], \"specimen\": " << specimen_json(cyl, cyl_report);
    if (spec.targets.tensile) json << ", \"disc\": " << specimen_json(dsc, disc_report);
    json << "}\n";
    std::ostringstream heading;
    heading << "Calibrated by rj-calibrate from " << vm["material"].as<std::string>() << ": "
            << r.message;
    rj::write_material_file(vm["output"].as<std::string>(), r.best, heading.str());
    rj::write_file_atomic(vm["report"].as<std::string>(), json.str());
    if (!r.converged) {
      rj::cli::info("rj-calibrate", r.message + "; the best result is written");
      return 3;
    }
    return 0;
  });
}
