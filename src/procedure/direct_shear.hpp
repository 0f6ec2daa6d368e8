#pragma once
// The numerical direct shear test of a jointed box specimen: a shear box of rigid walls split
// at the joint, the lower half fixed, the upper half moved along +x at constant velocity, and
// a top platen whose servo holds the normal stress (CNL) or raises it with the dilation,
// sigma_n = sigma_n0 + K dn (CNS). Phases: consolidate to sigma_n0, then shear.
//
// Stresses are over the area the two halves still share, (L - ds) W (the corrected area), and
// come from the forces of the smooth joints on the upper block (with joint-side checking they
// are the whole load between the blocks, until gouge carries some of it) and, measured
// independently, from the upper box's walls and the platen.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace rj {

struct DirectShear {
  double normal_stress = 1e6;            // sigma_n0 (Pa)
  double normal_stiffness = 0.0;         // K (Pa/m); 0: constant normal load
  double shear_displacement = 5e-3;      // m
  double velocity = 0.0;                 // m/s of the upper half; 0: step_displacement / dt
  double step_displacement = 0.0;        // m per time step when velocity is 0; 0: 5e-5 x rmin
  double gap = 0.0;                      // m between the halves around the joint's height range;
                                         // 0: 2.5 x the largest particle radius
  int rows = 400;                        // curve rows over the shear phase
  double ramp_displacement = 0.0;        // m of shear over which the upper half reaches its
                                         // velocity; 0: half the mean particle radius
  double consolidation_tolerance = 0.01; // relative error of sigma_n to end consolidation
  double equilibrium_ratio = 1e-2;       // and the unbalanced force ratio
  int64_t max_consolidation_steps = 200000;
  // The quasi-static check: a curve row that sets a new peak of tau while the upper block's
  // inertia, |sigma_n across the joint - sigma_n on the platen|, exceeds this share of the
  // platen's target, is a peak the block's inertia made. Unless a row within the bound rises
  // above it within half a mean particle radius of shear (or the curve's end), the shear
  // begins again from the consolidated state, with twice the start-up when that peak lay
  // within it, or else at half the velocity, at most max_restarts times. 0 turns it off.
  double inertia_bound = 0.01;
  int max_restarts = 4;
};

// One row of the shear curve (SI units). Displacements and stresses are the means over the
// steps since the previous row; counts are those at the row's step.
struct ShearRow {
  double time = 0.0;                 // s since the shear phase began
  double shear_displacement = 0.0;   // m
  double normal_displacement = 0.0;  // m, dilation positive (the platen's rise since shear began)
  double shear_stress = 0.0;         // Pa, from the forces across the joint
  double normal_stress = 0.0;        // Pa, from the forces across the joint
  double wall_shear_stress = 0.0;    // Pa, from the upper box's walls on the upper block
  double platen_normal_stress = 0.0; // Pa, from the platen, over the same shared area
  int64_t gouge_particles = 0;       // particles freed of all their bonds
  int64_t cracks_tension = 0, cracks_shear = 0, cracks_on_joint = 0;
  int64_t joints_bonded = 0, joints_sticking = 0, joints_sliding = 0, joints_open = 0;
  // Share of the joint surface shared by the two halves that is in contact
  // (joint/contact_map.hpp), at the row's last step.
  double contact_area_ratio = 0.0;
};

struct ShearRestartPoint;

// Where a test stands: everything, besides the model, that decides what happens next, so a
// run resumed from a checkpoint continues as the uninterrupted one.
struct ShearProgress {
  enum class Phase { consolidate = 0, shear = 1, done = 2 } phase = Phase::consolidate;
  int64_t phase_steps = 0;          // steps in the current phase
  double window_stress = 0.0;       // sum of the platen's sigma_n over the current 100-step
                                    // consolidation window
  double window_joint_stress = 0.0; // and of the joint's
  double velocity = 0.0;            // m/s of the upper half (fixed when shear begins)
  int64_t ramp_steps = 1;           // steps of the start-up (fixed when shear begins)
  double start_up = 0.0;            // m: the start-up displacement (fixed when shear begins)
  int restarts = 0;                 // times the shear began again (the quasi-static check)
  int suspect_row = -1;             // the peak row that carried too much inertia, until one within
                                    // the bound rises above it; -1: none
  double suspect_since = 0.0;       // m: the shear at the first such row since the last clean peak
  double shear_start_time = 0.0;    // s
  double upper_start_x = 0.0;       // m, the upper half's x- wall when shear began
  double platen_start_z = 0.0;      // m
  double lower_length = 0.0, width = 0.0; // m, the box's inner size in plan
  int64_t cracks_before = 0;              // cracks present when the test began
  int rows_done = 0;                      // curve rows recorded
  // Sums of ds, dn, tau and sigma_n (the joint's, then the walls') over the steps since the
  // last row: a row holds their means, as a logger that averages between samples, so the
  // block's small vibration does not show as noise on the curve.
  std::array<double, 6> row_sums{};
  double unloaded_from = -1.0; // m: the shear at the first row of the current stretch of rows
                               // without load across the joint; -1 while it carries load
  int64_t row_steps = 0;
  std::vector<ShearRow> rows;
  // The state and progress when shear began, where the quasi-static check begins the shear
  // again (in memory only; a run layer that resumes keeps it beside its checkpoints).
  std::shared_ptr<const ShearRestartPoint> restart_point;
};

struct ShearRestartPoint {
  Model model;
  ShearProgress progress;
};

// Builds the shear box around a jointed box specimen (which has no walls) and sets the
// platen's servo to the initial normal stress. Throws std::invalid_argument on a specimen
// without a joint or bad parameters.
ShearProgress start_direct_shear(Model& m, const DirectShear& spec);

// The readings of the box at this step.
ShearRow read_shear_box(const Model& m, const ShearProgress& s);

struct ShearEvents {
  // After each step: return false to stop early (the progress can be saved and resumed).
  std::function<bool(const Model&, const ShearProgress&)> after_step;
  std::function<void(const ShearRow&)> row;             // each curve row as it is recorded
  std::function<void(const std::string&)> phase_change; // "consolidated ...", "sheared ..."
};

// The joint lost its load in the middle of the shear: the block fell or jumped, and what
// follows is no quasi-static test (a spike when it lands is no strength).
struct ShearInstability : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs the test from where the progress stands to its end (or until after_step says stop).
// Throws std::runtime_error when consolidation does not reach the normal stress, and
// ShearInstability (after the row that shows it) when the normal stress across the joint stays
// below a twentieth of the platen's target, once the upper half is up to speed, in the rows
// of more than a mean particle radius of shear (a block in the air that long is no longer
// sheared quasi-statically; a shorter hop, as past a saw-tooth's apex at a high velocity, is
// not an instability).
void run_direct_shear(Model& m, const DirectShear& spec, ShearProgress& s,
                      const ShearEvents& events = {});

struct ShearSummary {
  double normal_stress = 0.0, normal_stiffness = 0.0;            // Pa, Pa/m
  double peak_shear_stress = 0.0, peak_shear_displacement = 0.0; // Pa, m
  double peak_normal_stress = 0.0;                               // Pa, sigma_n at the peak
  double residual_shear_stress = 0.0;     // Pa: mean over the last 10% of shear
  double residual_normal_stress = 0.0;    // Pa: the same for sigma_n
  double peak_dilation_angle = 0.0;       // deg: steepest dn/ds slope
  double final_normal_displacement = 0.0; // m
  int64_t cracks_tension = 0, cracks_shear = 0, cracks_on_joint = 0, cracks_off_joint = 0;
  int64_t gouge_particles = 0;          // at the end
  double peak_contact_area_ratio = 0.0; // at the peak's row
  // |sigma_n across the joint - sigma_n on the platen| / the platen's target at the peak's row:
  // the share of the load that went into the upper block's inertia (the quasi-static check).
  double peak_inertia_ratio = 0.0;
};

// The figures of a finished curve. The dilation slope is a least-squares fit over a window
// of a twentieth of the rows (at least 5).
ShearSummary summarize_shear(const std::vector<ShearRow>& rows, const DirectShear& spec);

// Velocity the test uses for the model's time step (m/s).
double shear_velocity(const Model& m, const DirectShear& spec);

// Time steps the shear phase still needs (for the estimate of the time left): the rest of
// the smooth start, then the rest of the shear at full speed.
int64_t shear_steps_left(const Model& m, const DirectShear& spec, const ShearProgress& s);

} // namespace rj
