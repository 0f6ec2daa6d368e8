#include "post/run_series.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace rj::post {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// A CSV file as rows of fields after a header that must equal `columns`, or their first
// N - optional_tail (files from before the last columns were added; the rows are as long as
// the header); blank lines skipped.
template <size_t N>
std::vector<std::pair<size_t, std::vector<std::string>>>
read_csv(const fs::path& file, const std::array<const char*, N>& columns,
         size_t optional_tail = 0) {
  if (!fs::is_regular_file(file)) throw std::runtime_error(file.string() + ": no such file");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw std::runtime_error(file.string() + ": empty file (no header row)");
  const std::vector<std::string> header = split(line);
  std::string expected;
  for (const char* c : columns) {
    if (!expected.empty()) expected += ',';
    expected += c;
  }
  const size_t width = header.size();
  bool same = width <= N && width + optional_tail >= N;
  for (size_t i = 0; same && i < width; ++i) same = header[i] == columns[i];
  if (!same)
    throw std::runtime_error(file.string() + ": header is '" + trim(line) + "', expected '" +
                             expected + "'");
  std::vector<std::pair<size_t, std::vector<std::string>>> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    std::vector<std::string> fields = split(line);
    if (fields.size() != width)
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": " +
                               std::to_string(fields.size()) + " fields, expected " +
                               std::to_string(width));
    rows.emplace_back(line_no, std::move(fields));
  }
  return rows;
}

double number(const fs::path& file, size_t line_no, const char* column, const std::string& text) {
  const std::string where = file.string() + ":" + std::to_string(line_no) + ": " + column;
  char* end = nullptr;
  const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw std::runtime_error(where + " '" + text + "' is not a number");
  if (!std::isfinite(v)) throw std::runtime_error(where + " is " + text + " (not finite)");
  return v;
}

const nlohmann::json& key(const nlohmann::json& j, const fs::path& file, const std::string& name,
                          const std::string& prefix = "") {
  const auto it = j.find(name);
  if (it == j.end())
    throw std::runtime_error(file.string() + ": missing key '" + prefix + name + "'");
  return *it;
}

double finite(const nlohmann::json& j, const fs::path& file, const std::string& name,
              const std::string& prefix = "") {
  const nlohmann::json& v = key(j, file, name, prefix);
  if (!v.is_number())
    throw std::runtime_error(file.string() + ": '" + prefix + name + "' is " +
                             (v.is_null() ? std::string("null (NaN?)") : "not a number"));
  const double x = v.get<double>();
  if (!std::isfinite(x))
    throw std::runtime_error(file.string() + ": '" + prefix + name + "' is not finite");
  return x;
}

long count(const nlohmann::json& j, const fs::path& file, const std::string& name) {
  const double x = finite(j, file, name, "cracks.");
  if (x < 0 || x != std::floor(x))
    throw std::runtime_error(file.string() + ": 'cracks." + name +
                             "' is not a non-negative whole number");
  return static_cast<long>(x);
}

bool agrees(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max({std::abs(a), std::abs(b), 1e-300});
}

} // namespace

std::vector<CurveSample> read_curve_csv(const fs::path& file) {
  std::vector<CurveSample> curve;
  // Runs from before the contact-area ratio (run format 2) have 15 columns: NaN for it.
  for (const auto& [line_no, f] : read_csv(file, kCurveColumns, 1)) {
    double v[kCurveColumns.size()];
    for (size_t i = 0; i < kCurveColumns.size(); ++i)
      v[i] = i < f.size() ? number(file, line_no, kCurveColumns[i], f[i]) : NAN;
    curve.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11],
                     v[12], v[13], v[14], v[15]});
  }
  if (curve.empty()) throw std::runtime_error(file.string() + ": no data rows after the header");
  return curve;
}

RunSummary read_run_summary(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw std::runtime_error(file.string() + ": no such file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::runtime_error(file.string() + ": not a JSON object");
  RunSummary s;
  s.normal_stress_pa = finite(j, file, "normal_stress_pa");
  s.normal_stiffness_pa_per_m = finite(j, file, "normal_stiffness_pa_per_m");
  s.peak_shear_stress_pa = finite(j, file, "peak_shear_stress_pa");
  s.peak_shear_displacement_m = finite(j, file, "peak_shear_displacement_m");
  s.residual_shear_stress_pa = finite(j, file, "residual_shear_stress_pa");
  s.peak_dilation_angle_deg = finite(j, file, "peak_dilation_angle_deg");
  const nlohmann::json& cracks = key(j, file, "cracks");
  if (!cracks.is_object()) throw std::runtime_error(file.string() + ": 'cracks' is not an object");
  s.cracks = {count(cracks, file, "tension"), count(cracks, file, "shear"),
              count(cracks, file, "on_joint"), count(cracks, file, "off_joint")};
  const nlohmann::json& specimen = key(j, file, "specimen");
  if (!specimen.is_string())
    throw std::runtime_error(file.string() + ": 'specimen' is not a string");
  s.specimen = specimen.get<std::string>();
  s.joint_area_m2 = finite(j, file, "joint_area_m2");
  s.shear_displacement_m = finite(j, file, "shear_displacement_m");
  s.velocity_m_per_s = finite(j, file, "velocity_m_per_s");
  if (j.contains("box_length_m")) {
    s.box_length_m = finite(j, file, "box_length_m");
    if (!(s.box_length_m > 0))
      throw std::runtime_error(file.string() + ": 'box_length_m' must be positive");
  }
  if (j.contains("peak_contact_area_ratio")) {
    s.peak_contact_area_ratio = finite(j, file, "peak_contact_area_ratio");
    if (!(s.peak_contact_area_ratio >= 0 && s.peak_contact_area_ratio <= 1))
      throw std::runtime_error(file.string() + ": 'peak_contact_area_ratio' outside 0-1");
  }
  if (j.contains("peak_normal_stress_pa")) {
    s.peak_normal_stress_pa = finite(j, file, "peak_normal_stress_pa");
    if (!(s.peak_normal_stress_pa > 0))
      throw std::runtime_error(file.string() + ": 'peak_normal_stress_pa' must be positive");
  }
  if (!(s.normal_stress_pa > 0))
    throw std::runtime_error(file.string() + ": 'normal_stress_pa' must be positive");
  return s;
}

Run read_run(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": no such run directory");
  Run run;
  run.dir = dir;
  run.name = fs::absolute(dir).lexically_normal().filename().string();
  if (run.name.empty())
    run.name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  run.summary = read_run_summary(dir / "summary.json");
  run.curve = read_curve_csv(dir / "curve.csv");
  if (fs::is_regular_file(dir / "final.vtp")) run.final_state = dir / "final.vtp";
  return run;
}

bool is_series_dir(const fs::path& dir) {
  return fs::is_regular_file(dir / "series.csv");
}

std::vector<Run> read_series(const fs::path& dir, const Warn& warn) {
  const fs::path file = dir / "series.csv";
  std::vector<Run> runs;
  const auto rows = read_csv(file, kSeriesColumns);
  if (rows.empty()) throw std::runtime_error(file.string() + ": no runs listed");
  std::string series_name = fs::absolute(dir).lexically_normal().filename().string();
  if (series_name.empty())
    series_name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  for (const auto& [line_no, f] : rows) {
    double v[kSeriesColumns.size() - 1];
    for (size_t i = 0; i + 1 < kSeriesColumns.size(); ++i)
      v[i] = number(file, line_no, kSeriesColumns[i], f[i]);
    if (f.back().empty())
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": empty run_dir");
    const fs::path run_dir = dir / f.back();
    if (!fs::is_directory(run_dir))
      throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": run directory " +
                               run_dir.string() + " does not exist");
    Run run = read_run(run_dir);
    run.name = series_name + "/" + f.back();
    const RunSummary& s = run.summary;
    const std::pair<const char*, std::pair<double, double>> checks[] = {
        {"normal_stress_pa", {v[0], s.normal_stress_pa}},
        {"peak_shear_stress_pa", {v[2], s.peak_shear_stress_pa}},
        {"residual_shear_stress_pa", {v[4], s.residual_shear_stress_pa}}};
    for (const auto& [name, pair] : checks)
      if (!agrees(pair.first, pair.second) && warn) {
        std::ostringstream m;
        m << file.string() << ":" << line_no << ": " << name << " " << pair.first
          << " differs from " << (run_dir / "summary.json").string() << " (" << pair.second
          << "); using summary.json";
        warn(m.str());
      }
    runs.push_back(std::move(run));
  }
  return runs;
}

std::vector<Run> read_inputs(const std::vector<fs::path>& dirs, const Warn& warn) {
  if (dirs.empty()) throw std::runtime_error("no run or series directory given");
  std::vector<Run> runs;
  for (const fs::path& d : dirs) {
    if (!fs::exists(d)) throw std::runtime_error(d.string() + ": no such directory");
    if (!fs::is_directory(d)) throw std::runtime_error(d.string() + ": not a directory");
    std::vector<Run> found;
    if (is_series_dir(d)) {
      found = read_series(d, warn);
    } else if (fs::exists(d / "summary.json") || fs::exists(d / "curve.csv")) {
      found.push_back(read_run(d));
    } else {
      throw std::runtime_error(d.string() +
                               ": neither a run directory (curve.csv, summary.json) nor a series "
                               "directory (series.csv)");
    }
    for (Run& r : found) runs.push_back(std::move(r));
  }
  std::set<fs::path> seen;
  for (const Run& r : runs) {
    const fs::path key = fs::weakly_canonical(r.dir);
    if (!seen.insert(key).second)
      throw std::runtime_error(r.dir.string() + ": the same run is given twice");
  }
  return runs;
}

} // namespace rj::post
