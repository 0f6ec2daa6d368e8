#pragma once
// Calibration of a bonded-particle material against lab values: the moduli Ec = Eb for
// Young's modulus, the stiffness ratios kappa = kappab for Poisson's ratio, the bond strengths
// for the UCS (and their tensile/shear ratio for the Brazilian strength), by secant updates
// on simulated tests of one specimen.
#include <functional>
#include <optional>
#include <vector>

#include "io/material_file.hpp"
#include "procedure/lab_tests.hpp"
#include "procedure/specimen.hpp"

namespace rj {

struct CalibrationTargets {
  double ucs = 0.0;   // Pa
  double young = 0.0; // Pa
  double poisson = 0.0;
  std::optional<double> tensile; // Pa (Brazilian)
};

struct CalibrationSpec {
  CalibrationTargets targets;
  double tolerance = 0.01; // relative, on every target
  int max_iterations = 10;
  CompressionTestSpec test;
};

struct CalibrationRow {
  int iteration = 0;
  double modulus = 0.0, stiffness_ratio = 0.0, tensile_mean = 0.0, shear_mean = 0.0; // inputs
  double ucs = 0.0, young = 0.0, poisson = 0.0, tensile = 0.0;                       // results
  double worst_error = 0.0; // largest relative error over the targets
  bool split = true;        // whether the Brazilian disc split (false: tensile is a lower bound)
};

struct CalibrationResult {
  std::vector<CalibrationRow> rows;
  MaterialFile best;
  CalibrationRow best_row;
  bool converged = false;
  std::string message; // why it stopped
};

// Throws std::invalid_argument naming an impossible target.
void check_targets(const CalibrationTargets& t);

// The material with the trial parameters of a row applied (Eb = Ec, kappab = kappa, the bond
// strengths' spreads kept in proportion to their means).
MaterialFile with_parameters(const MaterialFile& start, double modulus, double stiffness_ratio,
                             double tensile_mean, double shear_mean);

// Re-materials a specimen: the same particles and bonds with another material; bond strengths
// scale with the means, bond and contact loads restart from the bonded (stress-free) state.
Model rematerial(const Model& specimen, const Material& from, const Material& to);

CalibrationResult calibrate(const MaterialFile& start, const Model& cylinder, const Model* disc,
                            const CalibrationSpec& spec,
                            const std::function<void(const CalibrationRow&)>& on_row = {},
                            const Progress& progress = {});

} // namespace rj
