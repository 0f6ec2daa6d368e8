#pragma once
// Jointed box specimens for the direct shear tests, made once and kept in the build tree:
// every test of the suite runs as its own process, and a genesis takes a while. A file lock
// keeps two processes from making the same specimen at once.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <numbers>
#include <string>

#include "io/material_file.hpp"
#include "state/model_state.hpp"
#include "procedure/insert_joint.hpp"
#include "procedure/direct_shear.hpp"
#include "procedure/specimen.hpp"
#include "surface/synthetic.hpp"

namespace rj::test {

struct JointedBox {
  std::string name;
  Vec3 size;             // m
  double rmin = 4e-4;    // m
  SyntheticSpec surface; // placed at mid-height
  bool bonded_joint = false;
};

// The granite of the samples, with smooth-joint properties for the tests.
inline MaterialFile test_granite() {
  MaterialFile f = read_material_file(std::filesystem::path(RJ_SOURCE_DIR) /
                                      "samples/calibration/granite-calibrated.ini");
  f.material.smooth_joint.normal_stiffness = 5e13;
  f.material.smooth_joint.shear_stiffness = 2e13;
  f.material.smooth_joint.friction = std::tan(30.0 * std::numbers::pi / 180.0);
  f.material.smooth_joint.dilation_angle = 0.0;
  f.material.smooth_joint.tensile_strength = 5e6;
  f.material.smooth_joint.shear_strength = 10e6;
  return f;
}

inline std::filesystem::path jointed_box(const JointedBox& spec) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RJ_BIN_DIR) / ".." / "test-cache";
  fs::create_directories(dir);
  const fs::path file = dir / (spec.name + ".vtp");
  const int lock = ::open((dir / (spec.name + ".lock")).c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  if (!fs::exists(file)) {
    const MaterialFile mat = test_granite();
    SpecimenSpec s;
    s.shape = SpecimenShape::box;
    s.size = spec.size;
    s.rmin = spec.rmin;
    s.porosity = mat.porosity;
    s.isotropic_stress = mat.isotropic_stress;
    s.bond_gap = mat.bond_gap_ratio;
    s.seed = 7;
    Model m = make_specimen(mat.material, s);
    JointInsertion j;
    j.bonded = spec.bonded_joint;
    insert_joint(m, make_synthetic_surface(spec.surface), j);
    save_model(file, m);
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return file;
}

inline SyntheticSpec planar_surface(double length, double width) {
  SyntheticSpec s;
  s.kind = SyntheticKind::planar;
  s.length = length;
  s.width = width;
  s.resolution = 2e-3;
  return s;
}

inline SyntheticSpec sawtooth_surface(double length, double width, double angle_deg,
                                      double wavelength) {
  SyntheticSpec s;
  s.kind = SyntheticKind::sawtooth;
  s.length = length;
  s.width = width;
  s.resolution = 5e-4;
  s.angle = angle_deg * std::numbers::pi / 180.0;
  s.wavelength = wavelength;
  return s;
}

inline void make_bonds_unbreakable(Model& m) {
  for (ParallelBond& b : m.bonds) b.tensile_strength = b.shear_strength = 1e300;
}

struct Result {
  std::vector<ShearRow> rows;
  ShearSummary summary;
  Model model;
};

inline Result shear(Model m, DirectShear spec) {
  ShearProgress s = start_direct_shear(m, spec);
  run_direct_shear(m, spec, s);
  return {s.rows, summarize_shear(s.rows, spec), std::move(m)};
}

// The energy budget's terms, for a failure message: W = dEk + dEs + Ef + Eb + Ed + imbalance.
inline std::string budget_terms(const EnergyLedger& e) {
  return "W " + std::to_string(e.boundary_work) + " = dEk " +
         std::to_string(e.kinetic - e.kinetic_start) + " + dEs " +
         std::to_string(e.strain - e.strain_start) + " + Ef " + std::to_string(e.friction) +
         " + Eb " + std::to_string(e.bond_breakage) + " + Ed " + std::to_string(e.damping) +
         " + " + std::to_string(e.imbalance()) + " (J)";
}

inline double mean_diameter(const Model& m) {
  double s = 0.0;
  for (double r : m.particles.r) s += 2.0 * r;
  return s / static_cast<double>(m.particles.size());
}

// The row whose shear displacement is nearest ds.
inline const ShearRow& row_at(const std::vector<ShearRow>& rows, double ds) {
  const ShearRow* best = &rows.front();
  for (const ShearRow& r : rows)
    if (std::abs(r.shear_displacement - ds) < std::abs(best->shear_displacement - ds)) best = &r;
  return *best;
}

} // namespace rj::test
