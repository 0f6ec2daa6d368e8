#pragma once
// The analysis of a set of direct shear runs (envelope fits, Barton's prediction from the
// surface's Z2) and the report files written from it: summary.json, summary.csv, fits.csv and
// report.html. Drawing the figures is render/post_figures.hpp's job; this file only lists them.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "post/envelope_fit.hpp"
#include "post/run_series.hpp"

namespace rj::post {

struct PostOptions {
  std::optional<double> jcs_pa;         // joint wall compressive strength, Pa
  std::optional<double> basic_friction; // φb, rad
  std::filesystem::path surface_report; // rj-import's JSON report; empty: none
};

// What the rj-import report says about roughness along the shear (x).
struct SurfaceRoughness {
  std::filesystem::path file;
  double z2 = 0;                  // Z2 along x
  double sampling_interval_m = 0; // the interval Z2 was measured at
  double jrc = 0;                 // Tse & Cruden from z2, clamped to 0–20 as Barton's range
  double jrc_unclamped = 0;       // NaN for Z2 = 0
};

// Throws std::runtime_error naming the file and key when it is missing, not JSON, or lacks a
// finite z2_x / sampling_interval_m.
SurfaceRoughness read_surface_report(const std::filesystem::path& file);

// Barton's strength with JRC from Z2 at each run's normal stress, beside the measured peaks.
struct BartonPrediction {
  double jrc = 0;
  std::vector<double> shear_stress_pa; // per point, in Analysis::points order
  std::vector<double> residuals_pa;    // measured − predicted
  double rms_pa = 0;
};

struct Analysis {
  PostOptions options;
  std::vector<Run> runs;             // by normal stress, ascending (stable)
  std::vector<EnvelopePoint> points; // (σn, τpeak) of each run, same order
  MohrCoulombFit mohr_coulomb;
  PattonFit patton;
  std::optional<BartonFit> barton;           // needs --jcs and --basic-friction
  std::optional<SurfaceRoughness> surface;   // with --surface
  std::optional<BartonPrediction> barton_z2; // needs the surface, JCS and φb
  std::vector<std::string> notes;            // fits skipped, and why
};

// Fits the envelopes. Throws std::invalid_argument (one line) for fewer than 2 runs or a single
// normal stress (Mohr–Coulomb has two parameters) and std::runtime_error for a bad surface
// report; a missing --jcs or --basic-friction skips Barton with a note.
Analysis analyse(std::vector<Run> runs, const PostOptions& options);

// An image of the report, its file name relative to the report directory.
struct Figure {
  std::string kind; // "envelope", "shear_curves", "dilation_curves", "crack_curves", "damage"
  std::string file;
  std::string caption;
  std::string run; // the run's name, for a damage map
};

nlohmann::json summary_json(const Analysis& analysis, const std::vector<Figure>& figures);
// One row per run: measured values, cracks, and each envelope's strength at its normal stress.
std::string summary_csv(const Analysis& analysis);
// One row per fit: model, parameters, points used, RMS residual; skipped fits with their note.
std::string fits_csv(const Analysis& analysis);
// A page referencing the figures beside it (relative paths).
std::string report_html(const Analysis& analysis, const std::vector<Figure>& figures);

// Writes summary.json, summary.csv, fits.csv and report.html into dir (which must exist), each
// atomically (temporary + rename).
void write_report(const std::filesystem::path& dir, const Analysis& analysis,
                  const std::vector<Figure>& figures);

} // namespace rj::post
