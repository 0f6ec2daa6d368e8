// rj-specimen: a bonded-particle rock specimen (box, cylinder or disc) from a material file,
// saved as a model state, with a JSON summary of its genesis.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <optional>
#include <sstream>

#include "common/cli.hpp"
#include "common/json_number.hpp"
#include "io/atomic_file.hpp"
#include "io/material_file.hpp"
#include "procedure/insert_joint.hpp"
#include "procedure/pack.hpp"
#include "procedure/specimen.hpp"
#include "procedure/specimen_file.hpp"
#include "run/interrupt.hpp"
#include "state/model_state.hpp"
#include "surface/import.hpp"

namespace {

rj::Vec3 shape_size(rj::SpecimenShape shape, const std::vector<double>& v) {
  using rj::SpecimenShape;
  switch (shape) {
  case SpecimenShape::box:
    if (v.size() != 3) throw std::invalid_argument("--size of a box takes three edges X,Y,Z");
    return rj::Vec3(v[0], v[1], v[2]);
  case SpecimenShape::cylinder:
    if (v.size() != 2) throw std::invalid_argument("--size of a cylinder takes DIAMETER,HEIGHT");
    return rj::Vec3(v[0], v[0], v[1]);
  case SpecimenShape::disc:
    if (v.size() != 2) throw std::invalid_argument("--size of a disc takes DIAMETER,THICKNESS");
    return rj::Vec3(v[0], v[1], v[0]);
  }
  return rj::Vec3::Zero();
}

namespace po = rj::cli::po;

po::options_description options() {
  po::options_description opts("rj-specimen options");
  opts.add_options()("shape", po::value<std::string>()->required(),
                     "box, cylinder (axis z) or disc (axis y)")(
      "size", po::value<std::string>()->required(),
      "box: X,Y,Z; cylinder: DIAMETER,HEIGHT; disc: DIAMETER,THICKNESS (lengths, e.g. "
      "20mm,40mm)")("rmin", po::value<std::string>()->required(),
                    "smallest particle radius (length)")(
      "ratio", po::value<double>()->default_value(1.66, "1.66"), "largest / smallest radius")(
      "material", po::value<std::string>()->required(),
      "material file (INI)")("seed", po::value<unsigned long>()->default_value(1), "random seed")(
      "porosity", po::value<double>(), "target porosity (default: the material file's)")(
      "isotropic-stress", po::value<std::string>(),
      "locked-in isotropic stress before bonding (default: the material file's)")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads (0: default)")(
      "output,o", po::value<std::string>()->required(), "specimen state file (.vtp)")(
      "summary", po::value<std::string>(), "JSON summary of the genesis")(
      "joint", po::value<std::string>(),
      "joint surface (rj-import output, or any surface rj-import reads) to insert: its "
      "footprint is centred on the specimen's (or --joint-centre) and must cover it")(
      "joint-centre", po::value<std::string>(),
      "X,Y: the point of the joint surface (its own plan coordinates, lengths, e.g. 2mm,-4mm) "
      "under the specimen's centre; default: the centre of the surface's bounding box")(
      "joint-offset", po::value<std::string>()->default_value("0"),
      "height of the joint's mean plane above the specimen's mid-height (length)")(
      "joint-bonded",
      "bonds across the joint become bonded smooth joints (strengths from the "
      "material's [smooth_joint]); default: unbonded")("quiet,q", "no progress on stderr");
  return opts;
}

// The genesis settings of rj-calibrate's specimens of this material, with the options'
// changes.
rj::SpecimenSpec genesis_spec(const po::variables_map& vm, const rj::MaterialFile& mat) {
  const rj::SpecimenShape shape = rj::parse_shape(vm["shape"].as<std::string>());
  rj::SpecimenSpec spec =
      rj::specimen_spec_for(mat, shape,
                            shape_size(shape, rj::parse_quantity_list(vm["size"].as<std::string>(),
                                                                      rj::Dimension::length)),
                            rj::cli::quantity(vm, "rmin", rj::Dimension::length),
                            vm["ratio"].as<double>(), vm["seed"].as<unsigned long>());
  if (vm.count("porosity")) spec.porosity = vm["porosity"].as<double>();
  if (vm.count("isotropic-stress"))
    spec.isotropic_stress = rj::cli::quantity(vm, "isotropic-stress", rj::Dimension::stress);
  if (!(spec.ratio >= 1.0)) throw std::invalid_argument("--ratio must be at least 1");
  if (!rj::porosity_in_bounds(spec.porosity))
    throw std::invalid_argument(rj::porosity_bounds_message("--porosity", spec.porosity));
  if (!(spec.isotropic_stress > 0.0))
    throw std::invalid_argument("--isotropic-stress must be positive");
  return spec;
}

// What the tools offer when a scan does not cover the specimen.
constexpr const char* kCoverageHint =
    "; rj-import --crop max cuts the surface to that rectangle, --joint-centre X,Y puts the "
    "specimen on it";

// The joint to insert, when --joint names one.
struct JointRequest {
  std::string path;
  rj::TriangleMesh surface;
  rj::JointInsertion insertion;
};

// The surface is read before the genesis: a bad file fails at once, not after it.
std::optional<JointRequest> joint_request(const po::variables_map& vm,
                                          const rj::SpecimenSpec& spec) {
  if (!vm.count("joint")) {
    if (vm.count("joint-bonded") || !vm["joint-offset"].defaulted() || vm.count("joint-centre"))
      throw std::invalid_argument("--joint-offset, --joint-centre and --joint-bonded need --joint");
    return std::nullopt;
  }
  JointRequest j;
  j.path = vm["joint"].as<std::string>();
  j.surface = rj::load_surface(j.path);
  j.insertion.offset = rj::cli::quantity(vm, "joint-offset", rj::Dimension::length);
  j.insertion.bonded = vm.count("joint-bonded") > 0;
  if (vm.count("joint-centre")) {
    const std::vector<double> c =
        rj::parse_quantity_list(vm["joint-centre"].as<std::string>(), rj::Dimension::length);
    if (c.size() != 2) throw std::invalid_argument("--joint-centre: give X,Y");
    j.insertion.centre = Eigen::Vector2d(c[0], c[1]);
  }
  if (spec.shape != rj::SpecimenShape::box)
    throw std::invalid_argument("--joint needs --shape box (the shear box holds a box)");
  // Before the genesis: the particle centres will lie at least rmin inside the box.
  const rj::Bounds b = j.surface.bounds();
  const Eigen::Vector2d at = j.insertion.centre.value_or(
      Eigen::Vector2d(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y())));
  try {
    rj::require_coverage(
        j.surface, {at.x(), at.y(), spec.size.x() - 2 * spec.rmin, spec.size.y() - 2 * spec.rmin},
        0.5 * spec.rmin);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + kCoverageHint);
  }
  return j;
}

// The keys in the order they have always had; numbers at their former printf precision.
std::string summary_json(const rj::SpecimenSpec& spec, const rj::SpecimenReport& r,
                         const std::optional<JointRequest>& joint, const rj::JointReport& jr) {
  using rj::cli::printed;
  constexpr auto fixed = std::chars_format::fixed;
  nlohmann::ordered_json j;
  j["shape"] = rj::shape_name(spec.shape);
  j["size_m"] = {printed(spec.size.x(), 9), printed(spec.size.y(), 9), printed(spec.size.z(), 9)};
  j["rmin_m"] = printed(spec.rmin, 9);
  j["ratio"] = printed(spec.ratio, 6);
  j["seed"] = spec.seed;
  j["particles"] = r.particles;
  j["porosity"] = printed(r.porosity, 6, fixed);
  j["bulk_porosity"] = printed(r.bulk_porosity, 6, fixed);
  j["target_porosity"] = printed(spec.porosity, 6, fixed);
  j["coordination"] = printed(r.coordination, 4, fixed);
  j["contact_coordination"] = printed(r.contact_coordination, 4, fixed);
  j["bonds"] = r.bonds;
  j["floaters_removed"] = r.floaters_removed;
  j["locked_in_stress_pa"] = printed(r.locked_in_stress_pa, 6);
  j["target_isotropic_stress_pa"] = printed(spec.isotropic_stress, 6);
  j["max_bond_gap_m"] = printed(r.max_bond_gap, 6);
  j["bond_gap_tolerance_m"] = printed(spec.bond_gap * spec.rmin, 6);
  j["steps"] = r.steps;
  j["genesis_s"] = printed(r.genesis_s, 3, fixed);
  if (joint) {
    j["joint"] = joint->path;
    j["joint_offset_m"] = printed(joint->insertion.offset, 9);
    if (joint->insertion.centre)
      j["joint_centre_m"] = {printed(joint->insertion.centre->x(), 9),
                             printed(joint->insertion.centre->y(), 9)};
    j["joint_bonded"] = joint->insertion.bonded;
    j["smooth_joints"] = jr.smooth_joints;
    j["bonded_smooth_joints"] = jr.bonded_joints;
    j["bonds_replaced"] = jr.bonds_replaced;
    j["joint_area_m2"] = printed(jr.joint_area_m2, 9);
    j["particles_above"] = jr.particles_above;
    j["particles_below"] = jr.particles_below;
  }
  // A path that is not UTF-8 (Linux allows any bytes) gets U+FFFD for its bad bytes rather
  // than failing after the whole genesis: the summary stays valid JSON.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

} // namespace

int main(int argc, char** argv) {
  return rj::cli::run("rj-specimen", [&] {
    rj::install_interrupt_handlers("rj-specimen", rj::OnInterrupt::exit_now);
    po::options_description opts = options();
    po::variables_map vm;
    if (!rj::cli::parse(
            argc, argv, "rj-specimen",
            "rj-specimen --shape box|cylinder|disc --size ... --rmin R [--ratio 1.66] "
            "--material M.ini [--seed S] [--joint SURFACE [--joint-offset DZ] [--joint-centre X,Y] "
            "[--joint-bonded]] "
            "-o SPECIMEN.vtp [--summary S.json]",
            opts, nullptr, vm))
      return 0;
    rj::cli::require_output_dir(vm, "output");
    rj::cli::require_output_dir(vm, "summary");
    const rj::MaterialFile mat = rj::read_material_file(vm["material"].as<std::string>());
    const rj::SpecimenSpec spec = genesis_spec(vm, mat);
    const int threads = vm["threads"].as<int>();
    if (threads < 0) throw std::invalid_argument("--threads must not be negative");
    if (threads > 0) omp_set_num_threads(threads);
    const bool quiet = vm.count("quiet") > 0;
    // A warning even with --quiet: the material will not behave as its calibration says.
    if (const std::string w = rj::resolution_warning(mat, spec.rmin, spec.ratio); !w.empty())
      rj::cli::info("rj-specimen", w);
    const std::optional<JointRequest> joint = joint_request(vm, spec);

    rj::SpecimenReport r;
    rj::Model m = rj::make_specimen(mat.material, spec, &r, [&](const std::string& s) {
      if (!quiet) rj::cli::info("rj-specimen", s);
    });
    rj::JointReport jr;
    if (joint) {
      jr = rj::insert_joint(m, joint->surface, joint->insertion);
      if (!quiet) {
        std::ostringstream msg;
        msg << "joint inserted: " << jr.smooth_joints << " smooth joints (" << jr.bonded_joints
            << " bonded), " << jr.bonds_replaced << " bonds replaced, area "
            << jr.joint_area_m2 * 1e6 << " mm2";
        rj::cli::info("rj-specimen", msg.str());
      }
    }
    const std::string json = summary_json(spec, r, joint, jr);
    rj::save_specimen(vm["output"].as<std::string>(), m, spec);
    if (vm.count("summary"))
      rj::write_file_atomic(vm["summary"].as<std::string>(), json);
    else
      std::fputs(json.c_str(), stdout);
    return 0;
  });
}
