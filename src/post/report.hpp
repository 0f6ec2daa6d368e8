#pragma once
// The analysis of a set of direct shear runs (envelope fits to the mean peak of each normal
// stress, Barton's prediction from the surface's Z2 and Grasselli's from its θ*max/(C+1)) and
// the report files written from it: summary.json, summary.csv, strength.csv, fits.csv and
// report.html. Drawing the figures is render/post_figures.hpp's job; this file only lists them.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "post/ensemble.hpp"
#include "post/envelope_fit.hpp"
#include "post/grasselli.hpp"
#include "post/run_series.hpp"

namespace rj::post {

struct PostOptions {
  std::optional<double> jcs_pa;         // joint wall compressive strength, Pa
  std::optional<double> basic_friction; // φb, rad (also Grasselli's residual φr)
  std::optional<double> tensile_pa;     // σt of the intact rock, Pa (Grasselli)
  double schistosity = 0;               // Grasselli's α, rad: 0 for an isotropic rock
  std::filesystem::path surface_report; // rj-import's JSON report; empty: none
  // A material file (rj-calibrate's): the values not given above come from it, JCS from the UCS
  // its seeds reached, φb from its smooth joint's friction, σt from its tensile calibration.
  std::filesystem::path material;
};

// What the rj-import report says about roughness along the shear (x).
struct SurfaceRoughness {
  std::filesystem::path file;
  double z2 = 0;                  // Z2 along x
  double sampling_interval_m = 0; // the interval Z2 was measured at
  double jrc = 0;                 // Tse & Cruden from z2, clamped to 0–20 as Barton's range
  double jrc_unclamped = 0;       // NaN for Z2 = 0
  // A0, θ*max and C along +x (azimuth 0); absent from reports without a directional rose.
  std::optional<GrasselliRoughness> directional;
};

// Throws std::runtime_error naming the file and key when it is missing, not JSON, or lacks a
// finite z2_x / sampling_interval_m, or its azimuth-0 directional entry is malformed.
SurfaceRoughness read_surface_report(const std::filesystem::path& file);

// A criterion's strength at each envelope point, beside the measured (mean) peaks.
struct PredictionErrors {
  std::vector<double> shear_stress_pa; // per point, in Analysis::points order
  std::vector<double> residuals_pa;    // measured − predicted
  std::vector<double> errors;          // (measured − predicted) / predicted
  double rms_pa = 0;
  double max_abs_error = 0; // the largest |error|
};

// Barton's strength with JRC from Z2 (not fitted).
struct BartonPrediction : PredictionErrors {
  double jrc = 0, jcs_pa = 0, basic_friction = 0;
  double shear_stress(double normal_stress_pa) const {
    return barton_shear_stress(normal_stress_pa, jrc, jcs_pa, basic_friction);
  }
};

// Grasselli's strength from the surface's A0, θ*max and C along the shear (not fitted).
struct GrasselliPrediction : PredictionErrors {
  GrasselliRoughness roughness;
  double tensile_pa = 0, residual_friction = 0, schistosity = 0;
  double shear_stress(double normal_stress_pa) const {
    return grasselli_shear_stress(normal_stress_pa, roughness, tensile_pa, residual_friction,
                                  schistosity);
  }
};

struct Analysis {
  PostOptions options;                   // with the values taken from the material filled in
  std::vector<Run> runs;                 // by normal stress, ascending (stable)
  std::vector<EnvelopePoint> run_points; // (σn, τpeak) of each run, same order
  std::vector<StressGroup> groups;       // runs sharing a normal stress, by normal stress
  // What the envelopes are fitted to: the mean (σn, τpeak) of each group; the runs' own points
  // when every group holds one run.
  std::vector<EnvelopePoint> points;
  bool ensemble() const { return groups.size() < runs.size(); }
  MohrCoulombFit mohr_coulomb;
  PattonFit patton;
  std::optional<BartonFit> barton;              // needs --jcs and --basic-friction
  std::optional<SurfaceRoughness> surface;      // with --surface
  std::optional<BartonPrediction> barton_z2;    // needs the surface, JCS and φb
  std::optional<GrasselliPrediction> grasselli; // needs the surface's rose, σt and φb
  std::vector<std::string> notes;               // fits skipped, and why
};

// Fits the envelopes. Throws std::invalid_argument (one line) for fewer than 2 runs or a single
// normal stress (Mohr–Coulomb has two parameters) and std::runtime_error for a bad surface
// report or material file; a missing JCS, φb or σt skips what needs it with a note.
Analysis analyse(std::vector<Run> runs, const PostOptions& options);

// An image of the report, its file name relative to the report directory.
struct Figure {
  std::string
      kind; // "envelope", "shear_curves", "dilation_curves", "crack_curves", "contact_curves",
            // "scale_strength", "scale_displacement", "damage", "wall_damage"
  std::string file;
  std::string caption;
  std::string run; // the run's name, for a damage map
};

nlohmann::json summary_json(const Analysis& analysis, const std::vector<Figure>& figures);
// One row per run: measured values, cracks, and each envelope's strength at its normal stress.
std::string summary_csv(const Analysis& analysis);
// One row per envelope point (normal stress): runs, mean and standard deviation of each
// measured value, and the predicted peaks with their errors.
std::string strength_csv(const Analysis& analysis);
// One row per fit: model, parameters, points used, RMS residual; skipped fits with their note.
std::string fits_csv(const Analysis& analysis);
// A page referencing the figures beside it (relative paths).
std::string report_html(const Analysis& analysis, const std::vector<Figure>& figures);

// Writes summary.json, summary.csv, strength.csv, fits.csv and report.html into dir (which must
// exist), each atomically (temporary + rename).
void write_report(const std::filesystem::path& dir, const Analysis& analysis,
                  const std::vector<Figure>& figures);

} // namespace rj::post
