// What rj-post reads from a run folder: curve.csv (first byte even) or summary.json (odd). Each
// reads or is refused with std::runtime_error, and what it reads is finite.
#include <cmath>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "post/run_series.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool csv = data[0] % 2 == 0;
  const auto file = rj::fuzz::as_file(data + 1, size - 1, csv ? "-curve.csv" : "-summary.json");
  try {
    if (csv) {
      for (const rj::post::CurveSample& s : rj::post::read_curve_csv(file))
        if (!std::isfinite(s.time_s) || !std::isfinite(s.shear_displacement_m) ||
            !std::isfinite(s.shear_stress_pa) || !std::isfinite(s.normal_stress_pa) ||
            !std::isfinite(s.normal_displacement_m))
          rj::fuzz::broken("read_curve_csv returned a value that is not finite");
    } else {
      const rj::post::RunSummary s = rj::post::read_run_summary(file);
      if (!std::isfinite(s.peak_shear_stress_pa) || !std::isfinite(s.normal_stress_pa) ||
          !std::isfinite(s.peak_normal_stress_pa))
        rj::fuzz::broken("read_run_summary returned a value that is not finite");
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
