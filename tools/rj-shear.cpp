// rj-shear: numerical direct shear tests (CNL or CNS) of a jointed box specimen, one or a
// series of normal stresses, into a run directory that ParaView and rj-post read.
#include <cstdio>
#include <omp.h>
#include <sstream>

#include "common/cli.hpp"
#include "common/ranks.hpp"
#include "model/units.hpp"
#include "run/interrupt.hpp"
#include "run/shear_run.hpp"

namespace {

namespace po = rj::cli::po;

po::options_description options() {
  po::options_description opts("rj-shear options");
  opts.add_options()("specimen", po::value<std::string>(),
                     "jointed box specimen (rj-specimen --shape box --joint ...)")(
      "normal-stress", po::value<std::string>(),
      "initial normal stress sigma_n0 (stress), or a comma-separated list for a series, e.g. "
      "1MPa,5MPa,10MPa")("normal-stiffness", po::value<std::string>()->default_value("0"),
                         "CNS stiffness K (Pa/m, e.g. 1e12 or 1GPa/mm): sigma_n = sigma_n0 + "
                         "K dn; 0 holds the normal stress constant (CNL)")(
      "shear-displacement", po::value<std::string>()->default_value("5mm"),
      "shear displacement of the upper half (length)")(
      "velocity", po::value<std::string>(),
      "velocity of the upper half (m/s, or e.g. 0.5m/s); default: 5e-5 x the smallest radius "
      "per time step. The quasi-static check (--inertia-bound) may lower it")(
      "start-up", po::value<std::string>(),
      "shear displacement over which the upper half speeds up smoothly to the velocity "
      "(length); default: half the mean particle radius. The quasi-static check may lengthen "
      "it")("inertia-bound", po::value<std::string>()->default_value("1%"),
            "quasi-static check (a fraction: 0.01 or 1%): when a curve row that sets a new peak "
            "of tau has the upper block's inertia (the joint's sigma_n minus the platen's) above "
            "this share of sigma_n, and no row within it rises higher within half a mean radius "
            "of shear, the shear begins again from the consolidated state with twice the "
            "start-up (a peak within it) or half the velocity, at most 4 times; 0: off")(
      "gap", po::value<std::string>(),
      "gap between the box halves beyond the joint's height range (length); default: 2.5 x the "
      "largest particle radius, so that no grain of one block reaches the rims of the other "
      "half's walls")("rows", po::value<int>()->default_value(400),
                      "rows of curve.csv over the shear")(
      "frames", po::value<int>()->default_value(0),
      "ParaView frames over the shear (frames/*.vtp and frames.pvd), besides the first")(
      "energy",
      "keep the energy budget (slower: every contact adds its energies): summary.json's "
      "\"energy\" gives the "
      "walls' work since the test began and where it went, stored, dissipated by friction, "
      "by bonds breaking and by damping (J)")(
      "checkpoint-every", po::value<long>()->default_value(0),
      "time steps between checkpoints that --resume continues from (0: none)")(
      "stop-after", po::value<long>()->default_value(0),
      "stop after this many time steps, leaving a checkpoint (e.g. a batch time limit); 0: "
      "run to the end")("resume", po::value<std::string>(),
                        "continue the run or series in this directory from its checkpoint")(
      "threads", po::value<int>()->default_value(0),
      "OpenMP threads (0: default)")("output,o", po::value<std::string>(),
                                     "run directory (created)")("quiet,q", "no progress on stderr");
  return opts;
}

// The run's options, checked.
rj::ShearRunOptions run_options(const po::variables_map& vm) {
  if (!vm.count("specimen")) throw std::invalid_argument("no specimen file given");
  if (!vm.count("normal-stress")) throw std::invalid_argument("--normal-stress is required");
  if (!vm.count("output")) throw std::invalid_argument("-o RUN_DIR is required");
  rj::ShearRunOptions o;
  o.specimen = vm["specimen"].as<std::string>();
  o.normal_stresses =
      rj::parse_quantity_list(vm["normal-stress"].as<std::string>(), rj::Dimension::stress);
  o.test.normal_stiffness = rj::cli::quantity(vm, "normal-stiffness", rj::Dimension::stiffness);
  o.test.shear_displacement = rj::cli::quantity(vm, "shear-displacement", rj::Dimension::length);
  if (vm.count("velocity"))
    o.test.velocity = rj::cli::quantity(vm, "velocity", rj::Dimension::velocity);
  if (vm.count("start-up"))
    o.test.ramp_displacement = rj::cli::quantity(vm, "start-up", rj::Dimension::length);
  if (vm.count("gap")) o.test.gap = rj::cli::quantity(vm, "gap", rj::Dimension::length);
  o.test.inertia_bound = rj::cli::quantity(vm, "inertia-bound", rj::Dimension::dimensionless);
  if (!(o.test.inertia_bound >= 0.0 && o.test.inertia_bound < 1.0))
    throw std::invalid_argument(
        "--inertia-bound must be a fraction from 0 to below 1 (0.01 is 1%)");
  o.test.rows = vm["rows"].as<int>();
  o.frames = vm["frames"].as<int>();
  o.checkpoint_every = vm["checkpoint-every"].as<long>();
  o.energy = vm.count("energy") > 0;
  if (vm.count("velocity") && !(o.test.velocity > 0.0))
    throw std::invalid_argument("--velocity must be positive");
  if (vm.count("start-up") && !(o.test.ramp_displacement > 0.0))
    throw std::invalid_argument("--start-up must be positive");
  if (vm.count("gap") && !(o.test.gap > 0.0)) throw std::invalid_argument("--gap must be positive");
  if (o.test.rows < 2) throw std::invalid_argument("--rows must be at least 2");
  return o;
}

} // namespace

// The options that set the parameters of rj::run_shear and rj::start_direct_shear.
const rj::cli::OptionNames option_names = {{"specimen", "SPECIMEN"},
                                           {"normal_stresses", "--normal-stress"},
                                           {"normal_stress", "--normal-stress"},
                                           {"normal_stiffness", "--normal-stiffness"},
                                           {"shear_displacement", "--shear-displacement"},
                                           {"velocity", "--velocity"},
                                           {"ramp_displacement", "--start-up"},
                                           {"gap", "--gap"},
                                           {"inertia_bound", "--inertia-bound"},
                                           {"rows", "--rows"},
                                           {"frames", "--frames"},
                                           {"checkpoint_every", "--checkpoint-every"},
                                           {"run_directory", "-o"}};

int main(int argc, char** argv) {
  rj::cli::Ranks ranks(argc, argv);
  return rj::cli::run(
      "rj-shear",
      [&] {
        ranks.check();
        po::options_description opts = options();
        po::positional_options_description pos;
        pos.add("specimen", 1);
        po::variables_map vm;
        if (!rj::cli::parse(argc, argv, "rj-shear",
                            "rj-shear SPECIMEN.vtp --normal-stress 5MPa[,10MPa...] "
                            "[--normal-stiffness K] [--shear-displacement 5mm] [--velocity V] "
                            "[--frames N] [--checkpoint-every N] -o RUN_DIR\n"
                            "       rj-shear --resume RUN_DIR",
                            opts, &pos, vm))
          return 0;
        const int threads = vm["threads"].as<int>();
        if (threads < 0) throw std::invalid_argument("--threads must not be negative");
        if (threads > 0) omp_set_num_threads(threads);
        const long stop_after = vm["stop-after"].as<long>();
        if (stop_after < 0) throw std::invalid_argument("--stop-after must not be negative");
        const bool quiet = vm.count("quiet") > 0;
        // With several ranks, each says which it is: their runs' lines interleave.
        const std::string rank =
            ranks.count() > 1 ? "rank " + std::to_string(ranks.index()) + ": " : "";
        const rj::ShearLog log = [&](const std::string& s) {
          if (!quiet) rj::cli::info("rj-shear", rank + s);
        };

        rj::install_interrupt_handlers("rj-shear", rj::OnInterrupt::checkpoint);
        rj::ShearOutcome outcome;
        std::string dir;
        if (vm.count("resume")) {
          if (vm.count("specimen") || vm.count("normal-stress") || vm.count("output"))
            throw std::invalid_argument(
                "--resume takes only the run directory (its options are kept "
                "in run.json)");
          dir = vm["resume"].as<std::string>();
          outcome = rj::resume_shear(dir, log, stop_after, ranks.share());
          if (outcome.finished_before && ranks.first())
            rj::cli::info("rj-shear", dir + " had finished already: nothing to resume");
        } else {
          const rj::ShearRunOptions o = run_options(vm);
          dir = vm["output"].as<std::string>();
          outcome = rj::run_shear(o, dir, log, stop_after, ranks.share());
        }
        if (outcome.interrupted_by != 0) {
          const std::string where =
              outcome.stopped_at_step > 0
                  ? "at step " + std::to_string(outcome.stopped_at_step) + ", checkpoint written"
                  : "between the runs of the series";
          std::fprintf(stderr, "rj-shear: stopped by %s %s; continue with: rj-shear --resume %s\n",
                       rj::signal_name(outcome.interrupted_by), where.c_str(), dir.c_str());
          return 128 + outcome.interrupted_by;
        }
        if (!outcome.finished) { // stopped by --stop-after with a checkpoint: resumable
          if (outcome.stopped_at_step > 0)
            std::fprintf(stderr,
                         "rj-shear: %sstopped at step %ld after --stop-after; continue with: "
                         "rj-shear --resume %s\n",
                         rank.c_str(), static_cast<long>(outcome.stopped_at_step), dir.c_str());
          return 75;
        }
        if (!ranks.first()) return 0; // rank 0 reports the series
        std::printf("%-14s %-16s %-16s %-16s %-12s %-8s %-8s\n", "sigma_n_MPa", "peak_tau_MPa",
                    "peak_ds_mm", "residual_MPa", "dilation_deg", "cracks", "on_joint");
        for (const rj::ShearSummary& s : outcome.summaries)
          std::printf("%-14.4g %-16.4g %-16.4g %-16.4g %-12.2f %-8ld %-8ld\n",
                      s.normal_stress / 1e6, s.peak_shear_stress / 1e6,
                      s.peak_shear_displacement * 1e3, s.residual_shear_stress / 1e6,
                      s.peak_dilation_angle, static_cast<long>(s.cracks_tension + s.cracks_shear),
                      static_cast<long>(s.cracks_on_joint));
        return 0;
      },
      option_names);
}
