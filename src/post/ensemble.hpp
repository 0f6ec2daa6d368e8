#pragma once
// Seed ensembles: the runs of a series that share a normal stress, normal stiffness and box
// length (the same test on specimens of different seeds) and the mean and scatter of what they
// measured. A strength without its scatter is not a result, so the envelopes are fitted to these
// means.
#include <cstddef>
#include <vector>

#include "post/run_series.hpp"
#include "procedure/calibration.hpp" // Stats: mean and sample standard deviation

namespace rj::post {

struct StressGroup {
  double normal_stress_pa = 0;          // nominal, shared by the runs
  double normal_stiffness_pa_per_m = 0; // shared by the runs (0: constant normal load)
  std::vector<size_t> runs;             // indices into the runs given, in their order
  Stats envelope_normal_stress_pa;      // at the peak where the runs record it
  Stats peak_shear_stress_pa, peak_shear_displacement_m, residual_shear_stress_pa;
  Stats peak_dilation_angle_deg;
};

// Whether two runs' box lengths (m; 0 when not recorded) are one length. The box's walls stand
// at its packing's extents, so specimens of different seeds cut to one size differ by a fraction
// of a grain (0.05% measured on the scale series); lengths within 2% are one.
bool same_box_length(double a, double b);

// Runs whose nominal normal stress and normal stiffness agree within 1e-9 relative and whose box
// lengths are one length form a group; groups come in the order of their first run.
std::vector<StressGroup> group_by_normal_stress(const std::vector<Run>& runs);

} // namespace rj::post
