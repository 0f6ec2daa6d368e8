// rj-bench: times the solver on a bonded dense packing under uniaxial compression and prints
// one JSON line.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <malloc.h>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/resource.h>

#include "common/cli.hpp"
#include "common/json_number.hpp"
#include "common/ranks.hpp"
#include "procedure/benchmark.hpp"

namespace {

// A field of /proc/self/status in bytes (VmRSS, VmHWM), or -1.
long status_bytes(const std::string& key) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1)) * 1024L;
  return -1;
}

} // namespace

int main(int argc, char** argv) {
  // The process's own memory before any model exists: code, libraries, runtime.
  const long baseline_rss = status_bytes("VmRSS");
  rj::cli::Ranks ranks(argc, argv);
  return rj::cli::run("rj-bench", [&] {
    ranks.check();
    namespace po = rj::cli::po;
    po::options_description opts("rj-bench options");
    opts.add_options()("particles", po::value<size_t>()->default_value(20000),
                       "number of particles in the packing (about; floaters are removed)")(
        "steps", po::value<long>()->default_value(2000),
        "timed compression steps")("threads", po::value<int>()->default_value(0),
                                   "OpenMP threads (0: OMP_NUM_THREADS or all cores)")(
        "bond-gap", po::value<double>()->default_value(0.6),
        "bonding gap tolerance as a fraction of the smallest radius (sets the coordination)")(
        "seed", po::value<unsigned long>()->default_value(1), "random seed of the packing")(
        "strain-per-step", po::value<double>()->default_value(1e-7),
        "axial strain of the platens per time step (dimensionless; 1e-7 is quasi-static, 2e-6 "
        "breaks bonds within a few thousand steps)")(
        "packing", po::value<std::string>(),
        "state file (.vtp) of the bonded packing: loaded if it exists, else made and saved there "
        "(repeated runs skip the genesis)")(
        "save", po::value<std::string>(),
        "state file (.vtp) of the whole model after the timed steps (with MPI ranks, the model "
        "gathered from their slabs, as one process would have stepped it)")(
        "quiet,q", "no progress on stderr");
    po::variables_map vm;
    if (!rj::cli::parse(argc, argv, "rj-bench",
                        "rj-bench [--particles N] [--steps S] [--threads T]\n"
                        "Builds a bonded random dense packing (radius ratio 1.66), compresses it "
                        "uniaxially for S steps and prints one JSON line; genesis is not timed.\n"
                        "Under mpirun (a build with -DROCKJOINT_MPI=ON), the model is cut into one "
                        "slab of layers per rank, which step together as one model.",
                        opts, nullptr, vm))
      return 0;
    rj::BenchmarkSpec spec;
    spec.particles = vm["particles"].as<size_t>();
    spec.steps = vm["steps"].as<long>();
    spec.threads = vm["threads"].as<int>();
    spec.bond_gap = vm["bond-gap"].as<double>();
    spec.seed = vm["seed"].as<unsigned long>();
    if (spec.particles < 100) throw std::invalid_argument("--particles must be at least 100");
    if (spec.steps < 1) throw std::invalid_argument("--steps must be at least 1");
    if (spec.threads < 0) throw std::invalid_argument("--threads must not be negative");
    spec.strain_per_step = vm["strain-per-step"].as<double>();
    if (!(spec.strain_per_step > 0.0 && spec.strain_per_step < 0.01))
      throw std::invalid_argument("--strain-per-step must be above 0 and below 0.01");
    if (vm.count("packing")) spec.packing_file = vm["packing"].as<std::string>();
    if (vm.count("save")) spec.save_to = vm["save"].as<std::string>();
    const rj::SlabLinks links = ranks.slab_links();
    if (ranks.count() > 1) spec.slabs = &links;
    // Peak memory of the timed loop alone: hand freed genesis memory back, reset the
    // high-water mark (Linux: clear_refs 5), read VmHWM afterwards.
    spec.before_timing = [] {
      malloc_trim(0);
      std::ofstream("/proc/self/clear_refs") << "5";
    };
    long loop_rss = -1;
    spec.after_timing = [&] { loop_rss = status_bytes("VmHWM"); };
    const bool quiet = vm.count("quiet") > 0 || !ranks.first();
    const rj::BenchmarkResult r = rj::run_benchmark(spec, [&](const std::string& s) {
      if (!quiet) rj::cli::info("rj-bench", s);
    });
    if (!ranks.first()) return 0; // the first rank reports
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const long rss = usage.ru_maxrss * 1024L;
    // The keys in the order they have always had; numbers at their former printf precision.
    using rj::cli::printed;
    constexpr auto fixed = std::chars_format::fixed;
    nlohmann::ordered_json j;
    j["particles"] = r.particles;
    j["bonds_per_particle"] = printed(r.bonds_per_particle, 4, fixed);
    j["coordination"] = printed(r.coordination, 3, fixed);
    j["pairs_per_particle"] = printed(r.pairs_per_particle, 3, fixed);
    j["steps"] = r.steps;
    j["threads"] = r.threads;
    j["genesis_s"] = printed(r.genesis_s, 3, fixed);
    j["wall_s"] = printed(r.wall_s, 4, fixed);
    j["particle_steps_per_s"] = printed(r.particle_steps_per_s, 4);
    j["peak_rss_bytes"] = rss;
    j["baseline_rss_bytes"] = baseline_rss;
    j["loop_peak_rss_bytes"] = loop_rss;
    j["loop_bytes_per_particle"] =
        printed(static_cast<double>(loop_rss - baseline_rss) / r.particles, 1, fixed);
    j["neighbor_builds"] = r.neighbor_builds;
    j["cracks"] = r.cracks;
    j["axial_stress_pa"] = printed(r.axial_stress_pa, 5);
    j["ranks"] = r.slabs;
    if (r.slabs > 1) {
      j["ghost_particles"] = r.ghost_particles;
      j["halo_bytes_per_step"] = r.halo_bytes_per_step;
    }
    std::fputs((j.dump() + "\n").c_str(), stdout);
    return 0;
  });
}
