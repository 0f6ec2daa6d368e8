#pragma once
// Synthetic rj-shear outputs for the rj-post tests: run directories (curve.csv, summary.json,
// optional final.vtp) and series directories (series.csv + runs), in the formats rj-shear writes.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "io/vtk_xml.hpp"

namespace post_test {

namespace fs = std::filesystem;

struct RunSpec {
  double normal_stress_pa = 1e6;
  double peak_shear_stress_pa = 0.8e6;
  double peak_shear_displacement_m = 0.5e-3;
  double residual_fraction = 0.7; // residual / peak
  double dilation_angle_deg = 10; // dilation slope after the peak
  long tension = 12, shear = 3, on_joint = 11, off_joint = 4;
  int samples = 60;
  double total_displacement_m = 3e-3;
  bool final_state = false;
  double peak_normal_stress_pa = 0; // written when > 0 (rj-shear writes it)
  double normal_stiffness_pa_per_m = 0;
  double box_length_m = 0; // written when > 0 (rj-shear writes it)
};

// Shear stress rising linearly to the peak, then falling exponentially to the residual;
// normal displacement: slight contraction, then dilation at the given angle.
inline void write_run(const fs::path& dir, const RunSpec& s) {
  fs::create_directories(dir);
  std::ofstream csv(dir / "curve.csv");
  csv << "time_s,shear_displacement_m,normal_displacement_m,shear_stress_pa,normal_stress_pa,"
         "cracks_tension,cracks_shear,cracks_on_joint,joints_bonded,joints_sticking,"
         "joints_sliding,joints_open,wall_shear_stress_pa,platen_normal_stress_pa,"
         "gouge_particles\n";
  csv.precision(17);
  const double residual = s.residual_fraction * s.peak_shear_stress_pa;
  for (int k = 0; k < s.samples; ++k) {
    const double d = s.total_displacement_m * k / (s.samples - 1);
    const double tau = d <= s.peak_shear_displacement_m
                           ? s.peak_shear_stress_pa * d / s.peak_shear_displacement_m
                           : residual + (s.peak_shear_stress_pa - residual) *
                                            std::exp(-(d - s.peak_shear_displacement_m) / 0.5e-3);
    const double dn =
        d <= s.peak_shear_displacement_m
            ? -0.02 * d
            : -0.02 * s.peak_shear_displacement_m +
                  (d - s.peak_shear_displacement_m) * std::tan(s.dilation_angle_deg * M_PI / 180);
    const double f = static_cast<double>(k) / (s.samples - 1);
    csv << d / 1e-4 << ',' << d << ',' << dn << ',' << tau << ',' << s.normal_stress_pa << ','
        << std::lround(s.tension * f) << ',' << std::lround(s.shear * f) << ','
        << std::lround(s.on_joint * f) << ',' << 100 - k << ',' << k / 2 << ',' << k / 3 << ','
        << k / 4 << ',' << tau << ',' << s.normal_stress_pa << ',' << k / 5 << '\n';
  }
  nlohmann::json j = {{"normal_stress_pa", s.normal_stress_pa},
                      {"normal_stiffness_pa_per_m", s.normal_stiffness_pa_per_m},
                      {"peak_shear_stress_pa", s.peak_shear_stress_pa},
                      {"peak_shear_displacement_m", s.peak_shear_displacement_m},
                      {"residual_shear_stress_pa", residual},
                      {"peak_dilation_angle_deg", s.dilation_angle_deg},
                      {"cracks",
                       {{"tension", s.tension},
                        {"shear", s.shear},
                        {"on_joint", s.on_joint},
                        {"off_joint", s.off_joint}}},
                      {"specimen", "specimens/granite_joint.vtp"},
                      {"joint_area_m2", 0.01},
                      {"shear_displacement_m", s.total_displacement_m},
                      {"velocity_m_per_s", 0.01}};
  if (s.peak_normal_stress_pa > 0) j["peak_normal_stress_pa"] = s.peak_normal_stress_pa;
  if (s.box_length_m > 0) j["box_length_m"] = s.box_length_m;
  std::ofstream(dir / "summary.json") << j.dump(2) << "\n";
  if (s.final_state) {
    // Two layers of particles on either side of the joint, with a side array.
    rj::vtk::PolyData d;
    std::vector<double> r;
    std::vector<int32_t> side;
    for (int k = 0; k < 4; ++k)
      for (int j2 = 0; j2 < 4; ++j2)
        for (int i = 0; i < 8; ++i) {
          d.points.insert(d.points.end(), {2e-3 * i, 2e-3 * j2, -3e-3 + 2e-3 * k});
          r.push_back(1e-3);
          side.push_back(k < 2 ? -1 : 1);
        }
    for (int64_t i = 0; i < static_cast<int64_t>(r.size()); ++i) {
      d.verts.connectivity.push_back(i);
      d.verts.offsets.push_back(i + 1);
    }
    d.point_data.push_back({"radius_m", 1, r});
    d.point_data.push_back({"side", 1, side});
    rj::vtk::write_vtp(dir / "final.vtp", d);
  }
}

// A series directory: one run per spec, named sn_<MPa>MPa, listed in series.csv.
inline void write_series(const fs::path& dir, const std::vector<RunSpec>& specs) {
  fs::create_directories(dir);
  std::ofstream csv(dir / "series.csv");
  csv.precision(17);
  csv << "normal_stress_pa,normal_stiffness_pa_per_m,peak_shear_stress_pa,"
         "peak_shear_displacement_m,residual_shear_stress_pa,peak_dilation_angle_deg,"
         "cracks_tension,cracks_shear,cracks_on_joint,run_dir\n";
  for (const RunSpec& s : specs) {
    std::ostringstream name;
    name << "sn_" << s.normal_stress_pa / 1e6 << "MPa";
    write_run(dir / name.str(), s);
    csv << s.normal_stress_pa << ",0," << s.peak_shear_stress_pa << ','
        << s.peak_shear_displacement_m << ',' << s.residual_fraction * s.peak_shear_stress_pa << ','
        << s.dilation_angle_deg << ',' << s.tension << ',' << s.shear << ',' << s.on_joint << ','
        << name.str() << '\n';
  }
}

// Specs at the given normal stresses with peak = tau(σn).
inline std::vector<RunSpec> specs_for(const std::vector<double>& normal_stresses,
                                      const std::function<double(double)>& tau) {
  std::vector<RunSpec> out;
  for (double sn : normal_stresses) {
    RunSpec s;
    s.normal_stress_pa = sn;
    s.peak_shear_stress_pa = tau(sn);
    out.push_back(s);
  }
  return out;
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("rj_post_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct ToolRun {
  int code = -1;
  std::string err;
};

inline ToolRun run_post(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd =
      std::string(RJ_BIN_DIR) + "/rj-post " + args + " 2>" + err.string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

} // namespace post_test
