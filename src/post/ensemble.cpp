#include "post/ensemble.hpp"

#include <algorithm>
#include <cmath>

namespace rj::post {

namespace {

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

template <class Field>
Stats stats_of(const std::vector<Run>& runs, const StressGroup& g, Field field) {
  std::vector<double> values;
  for (size_t i : g.runs) values.push_back(field(runs[i].summary));
  return seed_stats(values);
}

} // namespace

bool same_box_length(double a, double b) {
  if (!(a > 0) || !(b > 0)) return !(a > 0) && !(b > 0);
  return std::abs(a - b) <= 0.02 * std::max(a, b);
}

std::vector<StressGroup> group_by_normal_stress(const std::vector<Run>& runs) {
  std::vector<StressGroup> groups;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunSummary& s = runs[i].summary;
    auto g = std::find_if(groups.begin(), groups.end(), [&](const StressGroup& x) {
      return same(x.normal_stress_pa, s.normal_stress_pa) &&
             same(x.normal_stiffness_pa_per_m, s.normal_stiffness_pa_per_m) &&
             same_box_length(runs[x.runs.front()].summary.box_length_m, s.box_length_m);
    });
    if (g == groups.end()) {
      groups.push_back({s.normal_stress_pa, s.normal_stiffness_pa_per_m, {}, {}, {}, {}, {}, {}});
      g = groups.end() - 1;
    }
    g->runs.push_back(i);
  }
  for (StressGroup& g : groups) {
    g.envelope_normal_stress_pa =
        stats_of(runs, g, [](const RunSummary& s) { return s.envelope_normal_stress_pa(); });
    g.peak_shear_stress_pa =
        stats_of(runs, g, [](const RunSummary& s) { return s.peak_shear_stress_pa; });
    g.peak_shear_displacement_m =
        stats_of(runs, g, [](const RunSummary& s) { return s.peak_shear_displacement_m; });
    g.residual_shear_stress_pa =
        stats_of(runs, g, [](const RunSummary& s) { return s.residual_shear_stress_pa; });
    g.peak_dilation_angle_deg =
        stats_of(runs, g, [](const RunSummary& s) { return s.peak_dilation_angle_deg; });
  }
  return groups;
}

} // namespace rj::post
