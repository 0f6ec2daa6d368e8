#pragma once
// Reads what rj-shear writes: a run directory (curve.csv, summary.json, optional final.vtp) or a
// series directory (series.csv and one run directory per normal stress). SI units throughout.
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rj::post {

// The columns of curve.csv, in file order.
inline constexpr std::array<const char*, 16> kCurveColumns = {"time_s",
                                                              "shear_displacement_m",
                                                              "normal_displacement_m",
                                                              "shear_stress_pa",
                                                              "normal_stress_pa",
                                                              "cracks_tension",
                                                              "cracks_shear",
                                                              "cracks_on_joint",
                                                              "joints_bonded",
                                                              "joints_sticking",
                                                              "joints_sliding",
                                                              "joints_open",
                                                              "wall_shear_stress_pa",
                                                              "platen_normal_stress_pa",
                                                              "gouge_particles",
                                                              "contact_area_ratio"};

// The columns of series.csv, in file order.
inline constexpr std::array<const char*, 10> kSeriesColumns = {
    "normal_stress_pa",         "normal_stiffness_pa_per_m",
    "peak_shear_stress_pa",     "peak_shear_displacement_m",
    "residual_shear_stress_pa", "peak_dilation_angle_deg",
    "cracks_tension",           "cracks_shear",
    "cracks_on_joint",          "run_dir"};

// One row of curve.csv.
struct CurveSample {
  double time_s = 0;
  double shear_displacement_m = 0, normal_displacement_m = 0;
  double shear_stress_pa = 0, normal_stress_pa = 0;
  double cracks_tension = 0, cracks_shear = 0, cracks_on_joint = 0;
  double joints_bonded = 0, joints_sticking = 0, joints_sliding = 0, joints_open = 0;
  double wall_shear_stress_pa = 0, platen_normal_stress_pa = 0, gouge_particles = 0;
  double contact_area_ratio = NAN; // NaN in runs from before it was recorded
};

struct CrackCounts {
  long tension = 0, shear = 0, on_joint = 0, off_joint = 0;
};

// summary.json of a run.
struct RunSummary {
  double normal_stress_pa = 0;
  double normal_stiffness_pa_per_m = 0;
  double peak_shear_stress_pa = 0;
  double peak_shear_displacement_m = 0;
  double residual_shear_stress_pa = 0;
  double peak_dilation_angle_deg = 0;
  CrackCounts cracks;
  std::string specimen;
  double joint_area_m2 = 0;
  double shear_displacement_m = 0;
  double velocity_m_per_s = 0;
  // Optional (rj-shear writes it): the normal stress at the peak, which under constant normal
  // stiffness differs from the initial one. 0 when absent.
  double peak_normal_stress_pa = 0;
  // Optional: the box's length along the shear (the joint's size), m; 0 when absent.
  double box_length_m = 0;
  // Optional: the share of the shared joint surface in contact at the peak; NaN when absent.
  double peak_contact_area_ratio = NAN;

  // The normal stress of the run's envelope point: at the peak when known, else the nominal.
  double envelope_normal_stress_pa() const {
    return peak_normal_stress_pa > 0 ? peak_normal_stress_pa : normal_stress_pa;
  }
};

struct Run {
  std::filesystem::path dir;
  std::string name; // the directory's name, or series/run for a run inside a series
  RunSummary summary;
  std::vector<CurveSample> curve;
  std::filesystem::path final_state; // dir/final.vtp when it exists, else empty
};

using Warn = std::function<void(const std::string&)>;

// Throws std::runtime_error with one line naming the file (and line, column or key) when the
// directory or a file is missing, a CSV header differs from the expected columns, a field is not
// a number, a value is NaN or infinite, or a required JSON key is missing or of the wrong type.
std::vector<CurveSample> read_curve_csv(const std::filesystem::path& file);
RunSummary read_run_summary(const std::filesystem::path& file);
Run read_run(const std::filesystem::path& dir);

// Whether dir is a series directory (holds series.csv).
bool is_series_dir(const std::filesystem::path& dir);

// The runs of a series in the order of series.csv. A row whose values disagree with its run's
// summary.json (by more than 1e-6 relative) is reported through warn; summary.json is used.
std::vector<Run> read_series(const std::filesystem::path& dir, const Warn& warn = {});

// Run and series directories as given on the command line, series expanded into their runs, in
// order. Throws when there is no input, a directory is missing, or the same run directory
// appears twice.
std::vector<Run> read_inputs(const std::vector<std::filesystem::path>& dirs, const Warn& warn = {});

} // namespace rj::post
