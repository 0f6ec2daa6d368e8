// Reading rj-shear's run and series directories: values come back, series expand into their
// runs, and malformed input is refused with one line naming the file and the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "post/report.hpp"
#include "post/run_series.hpp"
#include "test_post_fixtures.hpp"

using namespace rj::post;
using namespace post_test;

namespace {

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}

void replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  in.close();
  std::ofstream(file) << s;
}

class PostSeries : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

} // namespace

TEST_F(PostSeries, RunReadsBack) {
  RunSpec s;
  s.normal_stress_pa = 5e6;
  s.peak_shear_stress_pa = 4.2e6;
  s.samples = 40;
  s.final_state = true;
  write_run(dir / "r1", s);
  const rj::post::Run run = read_run(dir / "r1");
  EXPECT_EQ(run.name, "r1");
  EXPECT_DOUBLE_EQ(run.summary.normal_stress_pa, 5e6);
  EXPECT_DOUBLE_EQ(run.summary.peak_shear_stress_pa, 4.2e6);
  EXPECT_DOUBLE_EQ(run.summary.residual_shear_stress_pa, 0.7 * 4.2e6);
  EXPECT_EQ(run.summary.cracks.tension, 12);
  EXPECT_EQ(run.summary.cracks.off_joint, 4);
  EXPECT_EQ(run.summary.specimen, "specimens/granite_joint.vtp");
  ASSERT_EQ(run.curve.size(), 40u);
  EXPECT_DOUBLE_EQ(run.curve.back().shear_displacement_m, 3e-3);
  EXPECT_DOUBLE_EQ(run.curve.front().normal_stress_pa, 5e6);
  EXPECT_EQ(run.curve.back().joints_bonded, 100 - 39);
  EXPECT_EQ(run.final_state, dir / "r1" / "final.vtp");
}

TEST_F(PostSeries, SeriesExpandsInOrder) {
  write_series(dir / "s", specs_for({1e6, 10e6, 5e6}, [](double sn) { return 0.8 * sn; }));
  write_run(dir / "extra", RunSpec{});
  std::vector<std::string> warnings;
  const std::vector<rj::post::Run> runs =
      read_inputs({dir / "s", dir / "extra"}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].name, "s/sn_1MPa");
  EXPECT_EQ(runs[1].name, "s/sn_10MPa");
  EXPECT_DOUBLE_EQ(runs[1].summary.normal_stress_pa, 10e6);
  EXPECT_EQ(runs[3].name, "extra");
  EXPECT_TRUE(warnings.empty());
  // analyse() orders by normal stress; the extra run shares 1 MPa with the series' first, so
  // the two make one envelope point.
  const Analysis a = analyse(runs, {});
  EXPECT_DOUBLE_EQ(a.run_points[0].normal_stress_pa, 1e6);
  EXPECT_DOUBLE_EQ(a.run_points[3].normal_stress_pa, 10e6);
  ASSERT_EQ(a.points.size(), 3u);
  EXPECT_DOUBLE_EQ(a.points[2].normal_stress_pa, 10e6);
}

TEST_F(PostSeries, EnvelopeUsesTheNormalStressAtThePeak) {
  // Constant normal stiffness: the run started at 2 MPa and peaked at 2.6 MPa.
  RunSpec a, b;
  a.normal_stress_pa = 2e6;
  a.peak_normal_stress_pa = 2.6e6;
  b.normal_stress_pa = 5e6;
  write_run(dir / "a", a);
  write_run(dir / "b", b);
  const Analysis an = analyse(read_inputs({dir / "a", dir / "b"}), {});
  EXPECT_DOUBLE_EQ(an.runs[0].summary.normal_stress_pa, 2e6);
  EXPECT_DOUBLE_EQ(an.points[0].normal_stress_pa, 2.6e6);
  EXPECT_DOUBLE_EQ(an.points[1].normal_stress_pa, 5e6); // no peak value: the nominal one
  nlohmann::json j = nlohmann::json::parse(rj::read_file(dir / "a" / "summary.json"));
  j["peak_normal_stress_pa"] = -1;
  std::ofstream(dir / "a" / "summary.json") << j.dump();
  EXPECT_NE(error_of([&] { read_run(dir / "a"); }).find("'peak_normal_stress_pa' must be positive"),
            std::string::npos);
}

TEST_F(PostSeries, SeriesRowDisagreeingWithSummaryWarns) {
  write_series(dir / "s", specs_for({1e6, 2e6}, [](double sn) { return 0.8 * sn; }));
  replace_in(dir / "s" / "series.csv", "1000000,0,800000", "1000000,0,900000");
  std::vector<std::string> warnings;
  const auto runs = read_series(dir / "s", [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("peak_shear_stress_pa"), std::string::npos);
  EXPECT_DOUBLE_EQ(runs[0].summary.peak_shear_stress_pa, 0.8e6);
}

TEST_F(PostSeries, MissingDirectories) {
  EXPECT_NE(error_of([&] { read_inputs({dir / "nope"}); }).find("nope: no such directory"),
            std::string::npos);
  fs::create_directories(dir / "empty");
  EXPECT_NE(error_of([&] { read_inputs({dir / "empty"}); }).find("neither a run directory"),
            std::string::npos);
  write_series(dir / "s", specs_for({1e6, 2e6}, [](double sn) { return sn; }));
  fs::remove_all(dir / "s" / "sn_2MPa");
  const std::string e = error_of([&] { read_inputs({dir / "s"}); });
  EXPECT_NE(e.find("series.csv:3: run directory"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { read_inputs({}); }).find("no run or series directory"),
            std::string::npos);
}

TEST_F(PostSeries, SameRunTwice) {
  write_run(dir / "r", RunSpec{});
  EXPECT_NE(error_of([&] {
              read_inputs({dir / "r", dir / "r/."});
            }).find("given twice"),
            std::string::npos);
}

TEST_F(PostSeries, MalformedCurve) {
  write_run(dir / "r", RunSpec{});
  const fs::path csv = dir / "r" / "curve.csv";
  replace_in(csv, "shear_stress_pa,", "tau,");
  std::string e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("curve.csv: header is"), std::string::npos) << e;

  write_run(dir / "r", RunSpec{});
  { std::ofstream(csv, std::ios::app) << "1,2,3\n"; }
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("curve.csv:62: 3 fields, expected 15"), std::string::npos) << e;

  write_run(dir / "r", RunSpec{});
  { std::ofstream(csv, std::ios::app) << "1,2,abc,4,5,6,7,8,9,10,11,12,13,14,15\n"; }
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("curve.csv:62: normal_displacement_m 'abc' is not a number"), std::string::npos)
      << e;

  write_run(dir / "r", RunSpec{});
  { std::ofstream(csv, std::ios::app) << "1,2,3,nan,5,6,7,8,9,10,11,12,13,14,15\n"; }
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("curve.csv:62: shear_stress_pa is nan (not finite)"), std::string::npos) << e;

  std::ofstream(csv) << "time_s,shear_displacement_m,normal_displacement_m,shear_stress_pa,"
                        "normal_stress_pa,cracks_tension,cracks_shear,cracks_on_joint,"
                        "joints_bonded,joints_sticking,joints_sliding,joints_open,"
                        "wall_shear_stress_pa,platen_normal_stress_pa,gouge_particles\n";
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("no data rows"), std::string::npos) << e;
  fs::remove(csv);
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("curve.csv: no such file"), std::string::npos) << e;
}

TEST_F(PostSeries, MalformedSummary) {
  write_run(dir / "r", RunSpec{});
  const fs::path js = dir / "r" / "summary.json";
  replace_in(js, "\"peak_shear_stress_pa\": 800000.0", "\"peak_shear_stress_pa\": null");
  std::string e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("summary.json: 'peak_shear_stress_pa' is null"), std::string::npos) << e;

  write_run(dir / "r", RunSpec{});
  replace_in(js, "\"on_joint\"", "\"onjoint\"");
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("missing key 'cracks.on_joint'"), std::string::npos) << e;

  std::ofstream(js) << "{ not json";
  e = error_of([&] { read_run(dir / "r"); });
  EXPECT_NE(e.find("summary.json: not valid JSON"), std::string::npos) << e;
}

TEST_F(PostSeries, SurfaceReport) {
  std::ofstream(dir / "s.json") << R"({"z2_x": 0.2, "z2_y": 0.1, "sampling_interval_m": 0.0005,
                                      "jrc_x": 9.5})";
  const SurfaceRoughness s = read_surface_report(dir / "s.json");
  EXPECT_DOUBLE_EQ(s.z2, 0.2);
  EXPECT_DOUBLE_EQ(s.sampling_interval_m, 0.0005);
  EXPECT_NEAR(s.jrc, 32.2 + 32.47 * std::log10(0.2), 1e-12);
  std::ofstream(dir / "bad.json") << R"({"z2_y": 0.1})";
  EXPECT_NE(error_of([&] { read_surface_report(dir / "bad.json"); }).find("missing key 'z2_x'"),
            std::string::npos);
  EXPECT_FALSE(s.directional); // no rose: Grasselli has nothing to work with
  // The rose's azimuth-0 entry gives Grasselli's parameters along the shear.
  std::ofstream(dir / "rose.json") << R"({"z2_x": 0.2, "sampling_interval_m": 0.0005,
      "directional": [{"azimuth_deg": 0.0, "A0": 0.45, "theta_max_deg": 40, "C": 3},
                      {"azimuth_deg": 90.0, "A0": 0.5, "theta_max_deg": 30, "C": 2}]})";
  const SurfaceRoughness r = read_surface_report(dir / "rose.json");
  ASSERT_TRUE(r.directional);
  EXPECT_DOUBLE_EQ(r.directional->a0, 0.45);
  EXPECT_NEAR(r.directional->parameter() * 180 / M_PI, 10.0, 1e-12);
  std::ofstream(dir / "badrose.json") << R"({"z2_x": 0.2, "sampling_interval_m": 0.0005,
      "directional": [{"azimuth_deg": 0.0, "A0": 1.5, "theta_max_deg": 40, "C": 3}]})";
  EXPECT_NE(error_of([&] { read_surface_report(dir / "badrose.json"); }).find("directional[0]"),
            std::string::npos);
}

TEST_F(PostSeries, SeedEnsemblesGiveMeanAndSpreadAndTheFitsTakeTheMeans) {
  // Three seeds at each of 1, 4 and 10 MPa, peaks scattered by -d, 0, +d about the line
  // τ = 0.5 MPa + 0.7 σn: the means lie on it, each group's sample sd is d. Each seed's box is a
  // little longer (its walls stand at its own packing's extents): one length all the same.
  const double sn[] = {1e6, 4e6, 10e6}, d[] = {0.1e6, 0.2e6, 0.4e6};
  std::vector<fs::path> dirs;
  for (int i = 0; i < 3; ++i)
    for (int seed = 0; seed < 3; ++seed) {
      RunSpec s;
      s.normal_stress_pa = sn[i];
      s.peak_shear_stress_pa = 0.5e6 + 0.7 * sn[i] + (seed - 1) * d[i];
      s.peak_shear_displacement_m = (0.4 + 0.1 * seed) * 1e-3;
      s.box_length_m = 0.02 + seed * 1e-5;
      dirs.push_back(dir / ("sn" + std::to_string(i) + "_seed" + std::to_string(seed)));
      write_run(dirs.back(), s);
    }
  // The same stress under constant normal stiffness is another test: its own group.
  RunSpec cns;
  cns.normal_stress_pa = 4e6;
  cns.normal_stiffness_pa_per_m = 1e12;
  cns.peak_shear_stress_pa = 3.5e6;
  cns.box_length_m = 0.02;
  dirs.push_back(dir / "cns");
  write_run(dirs.back(), cns);
  std::ofstream(dir / "rose.json") << R"({"z2_x": 0.2, "sampling_interval_m": 0.0005,
      "directional": [{"azimuth_deg": 0.0, "A0": 0.45, "theta_max_deg": 40, "C": 3}]})";
  PostOptions o;
  o.jcs_pa = 100e6;
  o.basic_friction = 30 * M_PI / 180;
  o.tensile_pa = 8e6;
  o.surface_report = dir / "rose.json";
  const Analysis a = analyse(read_inputs(dirs), o);
  ASSERT_TRUE(a.ensemble());
  ASSERT_EQ(a.groups.size(), 4u);
  EXPECT_EQ(a.groups[1].runs.size(), 3u);
  EXPECT_EQ(a.groups[2].runs.size(), 1u); // the CNS run, after the CNL group of 4 MPa
  EXPECT_DOUBLE_EQ(a.groups[2].normal_stiffness_pa_per_m, 1e12);
  for (int k : {0, 1, 3}) {
    const int i = k == 3 ? 2 : k;
    EXPECT_NEAR(a.groups[k].peak_shear_stress_pa.mean, 0.5e6 + 0.7 * sn[i], 1e-6);
    EXPECT_NEAR(a.groups[k].peak_shear_stress_pa.sd, d[i], 1e-6);
    EXPECT_NEAR(a.groups[k].peak_shear_displacement_m.mean, 0.5e-3, 1e-15);
    EXPECT_NEAR(a.groups[k].peak_shear_displacement_m.sd, 0.1e-3, 1e-15);
  }
  EXPECT_EQ(a.groups[2].peak_shear_stress_pa.sd, 0.0);
  // Lengths within 2% are one length; a scale series' sizes are not, nor a run that records
  // none beside one that does.
  EXPECT_TRUE(same_box_length(0.02, 0.02002));
  EXPECT_FALSE(same_box_length(0.02, 0.025));
  EXPECT_TRUE(same_box_length(0.0, 0.0));
  EXPECT_FALSE(same_box_length(0.0, 0.02));
  // The fits take the four means; the CNS point (3.5 MPa at 4 MPa) lies off the line.
  ASSERT_EQ(a.points.size(), 4u);
  EXPECT_DOUBLE_EQ(a.points[1].shear_stress_pa, a.groups[1].peak_shear_stress_pa.mean);
  const std::vector<EnvelopePoint> means = {
      {1e6, 1.2e6}, {4e6, 3.3e6}, {4e6, 3.5e6}, {10e6, 7.5e6}};
  const MohrCoulombFit direct = fit_mohr_coulomb(means);
  EXPECT_NEAR(a.mohr_coulomb.cohesion_pa, direct.cohesion_pa, 1e-3);
  EXPECT_NEAR(a.mohr_coulomb.friction_angle, direct.friction_angle, 1e-12);
  // Each prediction beside each mean, with its error (measured - predicted) / predicted.
  ASSERT_TRUE(a.barton_z2 && a.grasselli);
  for (size_t k = 0; k < a.points.size(); ++k) {
    const double s = a.points[k].normal_stress_pa, t = a.points[k].shear_stress_pa;
    const double b = barton_shear_stress(s, a.surface->jrc, 100e6, 30 * M_PI / 180);
    const double g = grasselli_shear_stress(s, {0.45, 40 * M_PI / 180, 3}, 8e6, 30 * M_PI / 180);
    EXPECT_NEAR(a.barton_z2->shear_stress_pa[k], b, 1e-6);
    EXPECT_NEAR(a.barton_z2->errors[k], (t - b) / b, 1e-12);
    EXPECT_NEAR(a.grasselli->shear_stress_pa[k], g, 1e-6);
    EXPECT_NEAR(a.grasselli->errors[k], (t - g) / g, 1e-12);
  }
  // strength.csv: one row per group with the means, the spreads and the errors.
  std::istringstream csv(strength_csv(a));
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("normal_stress_pa,normal_stiffness_pa_per_m,runs,", 0), 0u);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, row)) {
    std::vector<std::string> f;
    std::stringstream ss(row);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    rows.push_back(f);
  }
  ASSERT_EQ(rows.size(), 4u);
  ASSERT_EQ(rows[3].size(), 17u);
  EXPECT_EQ(rows[3][2], "3");
  EXPECT_NEAR(std::stod(rows[3][5]), 7.5e6, 1e-3);
  EXPECT_NEAR(std::stod(rows[3][6]), 0.4e6, 1e-3);
  EXPECT_NEAR(std::stod(rows[3][16]), a.grasselli->errors[3], 1e-12);
}

TEST_F(PostSeries, NotesForImplausibleFits) {
  // Peaks on τ = σn tan 25° with φb = 30°: i < 0 and a negative JRC, each with a note; a
  // concave-up set of points gives a negative cohesion.
  write_series(dir / "s", specs_for({1e6, 5e6, 10e6},
                                    [](double sn) { return sn * std::tan(25 * M_PI / 180); }));
  PostOptions o;
  o.jcs_pa = 142.5e6;
  o.basic_friction = 30 * M_PI / 180;
  const Analysis a = analyse(read_inputs({dir / "s"}), o);
  auto has = [&](const Analysis& an, const std::string& text) {
    for (const std::string& n : an.notes)
      if (n.find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has(a, "Patton: i < 0"));
  EXPECT_TRUE(has(a, "outside the criterion's 0-20"));
  EXPECT_LT(a.barton->jrc, 0);
  EXPECT_TRUE(has(a, "no surface roughness report"));
  write_series(dir / "u", specs_for({1e6, 5e6, 10e6}, [](double sn) { return sn * sn / 10e6; }));
  EXPECT_TRUE(has(analyse(read_inputs({dir / "u"}), {}), "negative cohesion"));
}
