// rj-post end to end on synthetic rj-shear outputs: the report's JSON, CSV and HTML carry the
// fitted values, the HTML's images exist and are drawn; bad input gives one error line, a
// non-zero exit and no report.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>

#include "post/envelope_fit.hpp"
#include "post/grasselli.hpp"
#include "render/image.hpp"
#include "test_post_fixtures.hpp"

using namespace post_test;

namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kJcs = 142.5e6;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// data-key → data-value of the report's value spans.
std::map<std::string, double> html_values(const std::string& html) {
  std::map<std::string, double> v;
  const std::regex re("data-key=\"([^\"]+)\" data-value=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator();
       ++it)
    v[(*it)[1]] = std::stod((*it)[2]);
  return v;
}

std::vector<std::string> html_images(const std::string& html) {
  std::vector<std::string> srcs;
  const std::regex re("<img src=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator();
       ++it)
    srcs.push_back((*it)[1]);
  return srcs;
}

int distinct_colours(const rj::render::Image& im) {
  std::set<int> c;
  for (size_t i = 0; i + 2 < im.rgb.size(); i += 3)
    c.insert(im.rgb[i] << 16 | im.rgb[i + 1] << 8 | im.rgb[i + 2]);
  return static_cast<int>(c.size());
}

class PostTool : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir); }

  // A series at 1, 3, 10 MPa on Barton's curve with JRC 10, JCS 142.5 MPa, φb 30°; the 3 MPa
  // run has a final state.
  void barton_series() {
    auto specs = specs_for({1e6, 3e6, 10e6}, [](double sn) {
      return rj::post::barton_shear_stress(sn, 10, kJcs, 30 * kDeg);
    });
    specs[1].final_state = true;
    specs[2].tension = 40;
    write_series(dir / "series", specs);
  }
  fs::path dir;
};

} // namespace

TEST_F(PostTool, ReportCarriesFitsAndImages) {
  barton_series();
  // Z2 giving JRC 12 by Tse & Cruden.
  const double z2 = std::pow(10.0, (12 - 32.2) / 32.47);
  std::ofstream(dir / "surface.json") << "{\"z2_x\": " << std::setprecision(17) << z2
                                      << ", \"z2_y\": 0.1, \"sampling_interval_m\": 0.0005}\n";
  const fs::path out = dir / "report";
  const ToolRun r =
      run_post((dir / "series").string() + " --jcs 142.5MPa --basic-friction 30deg" +
                   " --surface " + (dir / "surface.json").string() + " -o " + out.string(),
               dir);
  ASSERT_EQ(r.code, 0) << r.err;

  // summary.json
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_NEAR(j["fits"]["barton"]["jrc"].get<double>(), 10.0, 0.1);
  EXPECT_NEAR(j["fits"]["barton"]["jcs_pa"].get<double>(), kJcs, 1e-3);
  EXPECT_LT(j["fits"]["barton"]["rms_pa"].get<double>(), 1.0);
  EXPECT_NEAR(j["fits"]["patton"]["basic_friction_deg"].get<double>(), 30.0, 1e-9);
  const double total = j["fits"]["patton"]["total_angle_deg"].get<double>();
  EXPECT_NEAR(j["fits"]["patton"]["asperity_angle_deg"].get<double>(), total - 30, 1e-9);
  EXPECT_GT(total, 40); // JRC 10 at these stresses is steeper than 40°
  EXPECT_EQ(j["fits"]["mohr_coulomb"]["residuals_pa"].size(), 3u);
  EXPECT_NEAR(j["surface"]["jrc_from_z2"].get<double>(), 12.0, 1e-9);
  EXPECT_NEAR(j["surface"]["sampling_interval_m"].get<double>(), 0.0005, 1e-15);
  ASSERT_EQ(j["barton_from_z2"]["shear_stress_pa"].size(), 3u);
  EXPECT_NEAR(j["barton_from_z2"]["shear_stress_pa"][2].get<double>(),
              rj::post::barton_shear_stress(10e6, 12, kJcs, 30 * kDeg), 1e-3);
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][2]["cracks"]["tension"].get<int>(), 40);
  EXPECT_EQ(j["runs"][0]["name"].get<std::string>(), "series/sn_1MPa");
  EXPECT_TRUE(j["runs"][0]["final_state"].is_null());
  EXPECT_FALSE(j["runs"][1]["final_state"].is_null());

  // report.html: every image exists, is a PNG and is drawn; the values match the JSON.
  const std::string html = slurp(out / "report.html");
  const std::vector<std::string> images = html_images(html);
  const std::set<std::string> set(images.begin(), images.end());
  EXPECT_EQ(set.size(), 5u);
  for (const char* f :
       {"envelope.png", "shear_curves.png", "dilation_curves.png", "crack_curves.png"})
    EXPECT_TRUE(set.count(f)) << f;
  bool damage = false;
  for (const std::string& src : images) {
    EXPECT_EQ(src.find('/'), std::string::npos) << "relative, beside the page: " << src;
    const rj::render::Image im = rj::render::read_png(out / src);
    EXPECT_GT(distinct_colours(im), 8) << src;
    damage = damage || src.rfind("damage_", 0) == 0;
  }
  EXPECT_TRUE(damage);
  EXPECT_NE(html.find("coloured by"), std::string::npos);
  const auto v = html_values(html);
  ASSERT_TRUE(v.count("barton.jrc"));
  EXPECT_NEAR(v.at("barton.jrc"), 10.0, 0.1);
  EXPECT_NEAR(v.at("mohr_coulomb.friction_angle_deg"),
              j["fits"]["mohr_coulomb"]["friction_angle_deg"].get<double>(), 1e-6);
  EXPECT_NEAR(v.at("mohr_coulomb.cohesion_mpa") * 1e6,
              j["fits"]["mohr_coulomb"]["cohesion_pa"].get<double>(), 1e-2);
  EXPECT_NEAR(v.at("patton.asperity_angle_deg"), total - 30, 1e-6);
  EXPECT_NEAR(v.at("barton_z2.jrc"), 12.0, 1e-6);
  EXPECT_NEAR(v.at("surface.z2"), z2, 1e-9);
  EXPECT_NEAR(v.at("runs.2.cracks_tension"), 40, 0);
  EXPECT_NEAR(v.at("runs.1.normal_stress_mpa"), 3.0, 1e-9);

  // summary.csv: a header and one row per run with Barton's fitted strength at its stress.
  std::istringstream csv(slurp(out / "summary.csv"));
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("run,normal_stress_pa,", 0), 0u);
  int rows = 0;
  while (std::getline(csv, row)) {
    std::vector<std::string> f;
    std::stringstream ss(row);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    // grasselli_shear_stress_pa empty (no rose, no sigma_t), peak_contact_area_ratio empty (the
    // fixture's summaries have none)
    ASSERT_EQ(f.size(), 19u) << row;
    const double sn = std::stod(f[2]), peak = std::stod(f[4]), barton = std::stod(f[14]);
    EXPECT_NEAR(barton, peak, 1e-6 * peak) << row;
    EXPECT_NEAR(std::stod(f[15]), rj::post::barton_shear_stress(sn, 12, kJcs, 30 * kDeg),
                1e-6 * peak);
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_NE(slurp(out / "fits.csv").find("\nbarton,"), std::string::npos);
  // No temporaries left beside the outputs.
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST_F(PostTool, WithoutJcsBartonIsSkippedWithANote) {
  write_run(dir / "a", RunSpec{});
  RunSpec b;
  b.normal_stress_pa = 4e6;
  b.peak_shear_stress_pa = 3e6;
  write_run(dir / "b", b);
  const ToolRun r = run_post(
      (dir / "a").string() + " " + (dir / "b").string() + " -o " + (dir / "out").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: Barton fit skipped: no JCS"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_TRUE(j["fits"]["barton"].is_null());
  EXPECT_TRUE(j["fits"]["patton"]["asperity_angle_deg"].is_null());
  // Two points: the Mohr-Coulomb line passes through both.
  EXPECT_NEAR(j["fits"]["mohr_coulomb"]["rms_pa"].get<double>(), 0, 1e-3);
  EXPECT_NEAR(std::tan(j["fits"]["mohr_coulomb"]["friction_angle_deg"].get<double>() * kDeg),
              (3e6 - 0.8e6) / 3e6, 1e-12);
  const std::string html = slurp(dir / "out" / "report.html");
  EXPECT_NE(html.find("skipped: needs JCS"), std::string::npos);
  EXPECT_EQ(html_images(html).size(), 4u); // no final states: no damage maps
}

TEST_F(PostTool, BadInputGivesOneLineAndNoReport) {
  barton_series();
  write_run(dir / "lone", RunSpec{});
  const fs::path out = dir / "out";
  struct Case {
    std::string args, message;
  };
  // Broken copies of the series, one fault each.
  fs::copy(dir / "series", dir / "nan", fs::copy_options::recursive);
  {
    std::ofstream(dir / "nan" / "sn_3MPa" / "curve.csv", std::ios::app)
        << "1,2,3,4,NaN,6,7,8,9,10,11,12,13,14,15\n";
  }
  fs::copy(dir / "series", dir / "short", fs::copy_options::recursive);
  { std::ofstream(dir / "short" / "sn_1MPa" / "curve.csv", std::ios::app) << "1,2,3\n"; }
  const std::vector<Case> cases = {
      {(dir / "missing").string(), "missing: no such directory"},
      {(dir / "nan").string(), "curve.csv:62: normal_stress_pa is NaN (not finite)"},
      {(dir / "short").string(), "curve.csv:62: 3 fields, expected 15"},
      {(dir / "lone").string(), "the envelope needs at least 2 runs"},
      {(dir / "series").string() + " --jcs 142.5mm", "--jcs"},
      {(dir / "series").string() + " --basic-friction 95deg", "--basic-friction: must lie in"},
      {(dir / "series").string() + " --surface " + (dir / "none.json").string(),
       "none.json: no such file"},
      {"", "no run or series directory given"},
  };
  for (const Case& c : cases) {
    const ToolRun r = run_post(c.args + " -o " + out.string(), dir);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("rj-post: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

TEST_F(PostTool, HelpNamesEveryOptionWithItsUnit) {
  const std::string cmd = std::string(RJ_BIN_DIR) + "/rj-post --help > " + (dir / "h").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string help = slurp(dir / "h");
  for (const char* s :
       {"--jcs", "MPa", "--basic-friction", "deg", "--surface", "--output", "series.csv", "--width",
        "pixels", "--tensile", "--schistosity", "--material"})
    EXPECT_NE(help.find(s), std::string::npos) << s;
}

TEST_F(PostTool, MaterialSuppliesJcsFrictionAndTensileForBartonAndGrasselli) {
  barton_series();
  // A calibrated material: UCS reached 150 MPa, smooth joint friction tan 32°, a direct tensile
  // strength of 12 MPa.
  std::string ini = slurp(fs::path(RJ_SOURCE_DIR) / "samples/calibration/granite-calibrated.ini");
  auto set = [&](const std::string& section, const std::string& key, const std::string& value) {
    const size_t at = ini.find("\n" + key + " = ", ini.find("[" + section + "]"));
    ASSERT_NE(at, std::string::npos) << key;
    const size_t end = ini.find('\n', at + 1);
    ini.replace(at + 1, end - at - 1, key + " = " + value);
  };
  set("calibration", "ucs_mean", "150MPa");
  set("smooth_joint", "friction", "0.62486935190932746");
  ini += "target_tensile = 12MPa\ntensile_mean = 12MPa\ntensile_sd = 0.5MPa\n"
         "tensile_test = direct\n";
  std::ofstream(dir / "m.ini") << ini;
  std::ofstream(dir / "surface.json")
      << R"({"z2_x": 0.15, "sampling_interval_m": 0.0005, "directional": [{"azimuth_deg": 0,
            "A0": 0.48, "theta_max_deg": 35, "C": 2.5}]})";
  const fs::path out = dir / "report";
  const ToolRun r =
      run_post((dir / "series").string() + " --material " + (dir / "m.ini").string() +
                   " --surface " + (dir / "surface.json").string() + " -o " + out.string(),
               dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("JCS = 150000000 Pa"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_NEAR(j["options"]["jcs_pa"].get<double>(), 150e6, 1e-6);
  EXPECT_NEAR(j["options"]["tensile_strength_pa"].get<double>(), 12e6, 1e-6);
  // φb is the smooth joint's friction angle (not the particles', 0 here).
  const double phi = j["options"]["basic_friction_deg"].get<double>();
  EXPECT_NEAR(phi, 32.0, 1e-9);
  const auto& g = j["grasselli"];
  ASSERT_FALSE(g.is_null()) << r.err;
  const rj::post::GrasselliRoughness rough{0.48, 35 * kDeg, 2.5};
  for (size_t k = 0; k < 3; ++k) {
    const double sn = j["envelope_points"][k]["normal_stress_pa"].get<double>();
    const double t = j["envelope_points"][k]["shear_stress_pa"].get<double>();
    const double want = rj::post::grasselli_shear_stress(sn, rough, 12e6, phi * kDeg);
    EXPECT_NEAR(g["shear_stress_pa"][k].get<double>(), want, 1e-6 * want);
    EXPECT_NEAR(g["errors"][k].get<double>(), (t - want) / want, 1e-9);
    const double b =
        rj::post::barton_shear_stress(sn, rj::post::jrc_from_z2(0.15), 150e6, phi * kDeg);
    EXPECT_NEAR(j["barton_from_z2"]["shear_stress_pa"][k].get<double>(), b, 1e-6 * b);
  }
  // The page shows them side by side, the same numbers.
  const auto v = html_values(slurp(out / "report.html"));
  EXPECT_NEAR(v.at("strength.2.grasselli_mpa") * 1e6, g["shear_stress_pa"][2].get<double>(), 1);
  EXPECT_NEAR(v.at("strength.2.grasselli_error_percent"), 100 * g["errors"][2].get<double>(), 1e-9);
  EXPECT_NEAR(v.at("grasselli.theta_deg"), 10.0, 1e-12);
  // Without a tensile strength anywhere, Grasselli is skipped with a note.
  const ToolRun s =
      run_post((dir / "series").string() + " --jcs 150MPa --basic-friction 32deg" + " --surface " +
                   (dir / "surface.json").string() + " -o " + (dir / "r2").string(),
               dir);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.err.find("Grasselli skipped: no tensile strength"), std::string::npos) << s.err;
}

// samples/scale-series.sh on small crops (rmin 0.8 mm, 0.4 mm of shear): the same surface cut
// to two lengths, sheared at one normal stress; rj-post's scale charts draw each length's peak.
TEST_F(PostTool, ScaleSeriesOfSmallCropsPlotsPeakAgainstLength) {
  const fs::path out = dir / "scale";
  const std::string cmd = "SIZES='18 26' RMIN=0.8mm RMS=0.2mm DISPLACEMENT=0.02 RJ_THREADS=1 "
                          "RJ_BIN=" RJ_BIN_DIR " bash " RJ_SOURCE_DIR "/samples/scale-series.sh " +
                          out.string() + " > " + (dir / "scale.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "scale.txt");
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "report" / "summary.json"));
  ASSERT_EQ(j["runs"].size(), 2u);
  const double l0 = j["runs"][0]["box_length_m"].get<double>(),
               l1 = j["runs"][1]["box_length_m"].get<double>();
  EXPECT_NEAR(std::max(l0, l1) / std::min(l0, l1), 26.0 / 18.0, 0.06); // the particles' reach
  // Different lengths are not seeds of one test: two envelope points, no ensemble.
  EXPECT_EQ(j["ensembles"].size(), 2u);
  // Each length's peak where it is on the strength chart (dots in the line's colour).
  const rj::render::Image im = rj::render::read_png(out / "report" / "scale_strength.png");
  EXPECT_GT(distinct_colours(im), 8);
  EXPECT_NE(slurp(out / "report" / "report.html").find("scale_displacement.png"),
            std::string::npos);
  EXPECT_NE(slurp(out / "table.txt").find("L_mm"), std::string::npos);
}
