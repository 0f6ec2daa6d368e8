// Material files, specimen genesis, the UCS and Brazilian tests and the calibration, on
// specimens small enough for the suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "common/json_number.hpp"
#include "io/atomic_file.hpp"
#include "io/material_file.hpp"
#include "procedure/calibration.hpp"
#include "procedure/lab_tests.hpp"
#include "procedure/pack.hpp"
#include "procedure/specimen.hpp"
#include "solve/balance.hpp"
#include "state/model_state.hpp"

namespace rj {
namespace {

const std::string sample_material = std::string(RJ_SOURCE_DIR) + "/samples/granite.ini";

std::string message_of(const std::string& text) {
  try {
    parse_material_text(text, "m.ini");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MaterialFile, SampleReadsWithUnits) {
  const MaterialFile m = read_material_file(sample_material);
  EXPECT_DOUBLE_EQ(m.material.contact.modulus, 45e9);
  EXPECT_DOUBLE_EQ(m.material.bond.tensile_mean, 120e6);
  EXPECT_DOUBLE_EQ(m.material.contact.friction, 0.0);
  EXPECT_DOUBLE_EQ(m.isotropic_stress, 1e5);
  EXPECT_DOUBLE_EQ(m.material.smooth_joint.normal_stiffness, 50e12); // "50GPa/mm"
  EXPECT_FALSE(m.material.bond.coulomb);
}

TEST(MaterialFile, TextRoundTrips) {
  MaterialFile m = read_material_file(sample_material);
  m.material.bond.coulomb = true;
  m.material.bond.friction_angle = 30.0 * std::acos(-1.0) / 180.0;
  const MaterialFile back = parse_material_text(material_file_text(m, "round trip"), "rt.ini");
  EXPECT_DOUBLE_EQ(back.material.contact.modulus, m.material.contact.modulus);
  EXPECT_TRUE(back.material.bond.coulomb);
  EXPECT_NEAR(back.material.bond.friction_angle, m.material.bond.friction_angle, 1e-15);
  EXPECT_DOUBLE_EQ(back.material.smooth_joint.shear_stiffness,
                   m.material.smooth_joint.shear_stiffness);
}

TEST(MaterialFile, BadFilesNameTheKey) {
  const std::string good = read_file(sample_material);
  EXPECT_EQ(message_of(good + "\n[bond]\ncolour = red\n"), "m.ini: unknown key 'bond.colour'");
  // A key holding Boost's own placeholder text, on which its what() loops forever (found by
  // fuzzing; io/option_error.hpp).
  EXPECT_EQ(message_of(good + "\n[bond]\n%canonical_option% = 1\n"),
            "m.ini: unknown key 'bond.%canonical_option%'");
  EXPECT_EQ(message_of(good + "\n[bond]\n%canonical_option%\n"),
            "m.ini: a line that is neither 'key = value', a [section] nor a # comment");
  std::string missing = good;
  missing.replace(missing.find("damping = 0.7"), 13, "");
  EXPECT_EQ(message_of(missing), "m.ini: missing key 'solver.damping'");
  std::string bad = good;
  bad.replace(bad.find("modulus = 45GPa"), 15, "modulus = 45 parsecs");
  EXPECT_NE(message_of(bad).find("particle.modulus"), std::string::npos);
  std::string negative = good;
  negative.replace(negative.find("tensile_mean = 120MPa"), 21, "tensile_mean = -1MPa");
  EXPECT_EQ(message_of(negative), "m.ini: bond.tensile_mean must be positive");
  EXPECT_EQ(message_of(good + "\n[bond]\ncohesion_mean = 1MPa\n").find("not both") !=
                std::string::npos,
            true);
  EXPECT_THROW(read_material_file("/nonexistent/m.ini"), std::runtime_error);
}

SpecimenSpec small_cylinder() {
  const MaterialFile mat = read_material_file(sample_material);
  SpecimenSpec s;
  s.shape = SpecimenShape::cylinder;
  s.size = Vec3(6e-3, 6e-3, 12e-3);
  s.rmin = 0.4e-3;
  s.porosity = mat.porosity;
  s.isotropic_stress = mat.isotropic_stress;
  s.bond_gap = mat.bond_gap_ratio;
  return s;
}

struct Shared {
  MaterialFile mat;
  SpecimenSpec spec;
  SpecimenReport report;
  Model cylinder;
};

const Shared& shared() {
  static const Shared s = [] {
    Shared out;
    out.mat = read_material_file(sample_material);
    out.spec = small_cylinder();
    out.cylinder = make_specimen(out.mat.material, out.spec, &out.report);
    return out;
  }();
  return s;
}

TEST(Genesis, BondsWithinGapAndNoFloaters) {
  const Shared& s = shared();
  const Model& m = s.cylinder;
  ASSERT_GT(m.particles.size(), 200u);
  const double tolerance = s.spec.bond_gap * s.spec.rmin;
  std::vector<int> bonds(m.particles.size(), 0);
  for (const ParallelBond& b : m.bonds) ++bonds[b.i], ++bonds[b.j];
  EXPECT_LE(s.report.max_bond_gap, tolerance);
  for (size_t k = 0; k < bonds.size(); ++k)
    ASSERT_GE(bonds[k], 3) << "particle " << m.particles.id[k];
  // Every particle's centre lies in the cylinder.
  for (const Vec3& x : m.particles.x) {
    const double rho = std::hypot(x.x() - 3e-3, x.y() - 3e-3);
    EXPECT_LE(rho, 3e-3 + 0.2 * s.spec.rmin);
  }
  EXPECT_EQ(s.report.bonds, m.bonds.size());
}

// The genesis quality figures, with the tolerances (the locked-in stress
// within 20%), on a 12 mm box of about 1,700 particles. The shared 6 mm cylinder above is
// 4.5 particles across and has 318 particles, three quarters of them on its surface: its
// bond coordination (7.7) and bulk porosity (0.38) are those of its surface layer, not of the
// packing, so the packing's figures are checked on a box (docs/specimen.md).
struct GenesisBox {
  SpecimenSpec spec;
  SpecimenReport report;
  Model model;
};

const GenesisBox& genesis_box() {
  static const GenesisBox g = [] {
    GenesisBox out;
    const MaterialFile mat = read_material_file(sample_material);
    out.spec = small_cylinder();
    out.spec.shape = SpecimenShape::box;
    out.spec.size = Vec3(12e-3, 12e-3, 12e-3);
    out.model = make_specimen(mat.material, out.spec, &out.report);
    return out;
  }();
  return g;
}

TEST(Genesis, PorosityCoordinationLockedInStress) {
  const GenesisBox& g = genesis_box();
  ASSERT_GT(g.report.particles, 1000u);
  // Porosity of the packing away from the walls' ordered layers.
  EXPECT_NEAR(g.report.porosity, g.spec.porosity, 0.005);
  // The walls' layers are looser: the whole box is more porous than its core.
  EXPECT_GT(g.report.bulk_porosity, g.report.porosity);
  EXPECT_GE(g.report.coordination, 8.0);
  EXPECT_LE(g.report.coordination, 12.0);
  EXPECT_NEAR(g.report.locked_in_stress_pa, g.spec.isotropic_stress, 0.2 * g.spec.isotropic_stress);
  // No floaters: every particle has at least 3 bonds, each within the gap tolerance.
  std::vector<int> bonds(g.model.particles.size(), 0);
  for (const ParallelBond& b : g.model.bonds) ++bonds[b.i], ++bonds[b.j];
  for (size_t k = 0; k < bonds.size(); ++k)
    ASSERT_GE(bonds[k], 3) << "particle " << g.model.particles.id[k];
  EXPECT_LE(g.report.max_bond_gap, g.spec.bond_gap * g.spec.rmin);
}

// The jamming porosity must not depend on the packing's size: a box of 19 grains across
// (7,600 particles) against the 12 mm one (11 across). Under a heavy damping while packing the
// larger boxes jammed looser (core porosity 0.363 at 12 mm, 0.368 for 50,000 particles).
TEST(Genesis, PorosityIndependentOfSize) {
  const GenesisBox& g = genesis_box();
  const MaterialFile mat = read_material_file(sample_material);
  SpecimenSpec s = g.spec;
  s.size = Vec3(20e-3, 20e-3, 20e-3);
  SpecimenReport r;
  make_specimen(mat.material, s, &r);
  ASSERT_GT(r.particles, 7000u);
  EXPECT_NEAR(r.porosity, s.porosity, 0.005);
  EXPECT_NEAR(r.porosity, g.report.porosity, 0.003);
  EXPECT_NEAR(r.locked_in_stress_pa, s.isotropic_stress, 0.2 * s.isotropic_stress);
}

TEST(Genesis, SameSpecimenWhateverTheThreadCount) {
  const MaterialFile mat = read_material_file(sample_material);
  SpecimenSpec s = small_cylinder();
  s.shape = SpecimenShape::box;
  s.size = Vec3(4.5e-3, 4.5e-3, 4.5e-3);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Model a = make_specimen(mat.material, s);
  omp_set_num_threads(2);
  const Model b = make_specimen(mat.material, s);
  omp_set_num_threads(before);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  ASSERT_EQ(a.bonds.size(), b.bonds.size());
  for (size_t k = 0; k < a.particles.size(); ++k) {
    ASSERT_EQ(a.particles.id[k], b.particles.id[k]);
    ASSERT_EQ(a.particles.x[k], b.particles.x[k]);
  }
}

UcsResult ucs_with(double modulus_factor, double strength_factor) {
  const Shared& s = shared();
  const Material& m0 = s.mat.material;
  const MaterialFile trial =
      with_parameters(s.mat, modulus_factor * m0.contact.modulus, m0.contact.stiffness_ratio,
                      strength_factor * m0.bond.tensile_mean, strength_factor * m0.bond.shear_mean);
  return run_ucs(rematerial(s.cylinder, m0, trial.material), CompressionTestSpec{});
}

TEST(Ucs, ElasticPartPeakAndTensileCracks) {
  const UcsResult r = ucs_with(1.0, 1.0);
  ASSERT_GT(r.curve.size(), 20u);
  EXPECT_GT(r.ucs, 20e6);
  // A linear elastic part: the tangent over 25-75% of the peak is the secant at 50%.
  EXPECT_NEAR(r.young_tangent / r.young_secant, 1.0, 0.1);
  // A peak: the curve ends well below it.
  EXPECT_LT(r.curve.back().axial_stress, 0.8 * r.ucs);
  EXPECT_GT(r.peak_strain, 0.0);
  EXPECT_GT(r.tensile_cracks_at_peak, r.shear_cracks_at_peak);
  EXPECT_GT(r.poisson, 0.0);
  EXPECT_LT(r.poisson, 0.5);
  const std::string csv = curve_csv(r.curve);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "axial_strain,axial_stress_pa,lateral_strain,platen_force_n,tensile_cracks,shear_cracks");
}

TEST(Ucs, YoungModulusFollowsEcNotStrength) {
  const UcsResult base = ucs_with(1.0, 1.0);
  const UcsResult stiff = ucs_with(2.0, 2.0); // strengths doubled too: same strain at peak
  const UcsResult strong = ucs_with(1.0, 2.0);
  EXPECT_NEAR(stiff.young_secant / base.young_secant, 2.0, 0.06);
  EXPECT_NEAR(strong.young_secant / base.young_secant, 1.0, 0.03);
  EXPECT_NEAR(strong.ucs / base.ucs, 2.0, 0.3);
}

TEST(Ucs, QuasiStaticAtTheDefaultRate) {
  const Shared& s = shared();
  CompressionTestSpec slow;
  slow.strain_per_step = 0.5 * CompressionTestSpec{}.strain_per_step;
  const UcsResult base = run_ucs(s.cylinder, CompressionTestSpec{});
  const UcsResult half = run_ucs(s.cylinder, slow);
  EXPECT_NEAR(half.ucs / base.ucs, 1.0, 0.02);
  EXPECT_NEAR(half.young_secant / base.young_secant, 1.0, 0.02);
}

TEST(Calibration, ImpossibleTargetsAreRefused) {
  CalibrationTargets t{142.5e6, 48.4e9, 0.6, {}};
  try {
    check_targets(t);
    FAIL() << "accepted a Poisson's ratio of 0.6";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Poisson"), std::string::npos);
  }
  t.poisson = 0.25;
  t.tensile = 200e6;
  EXPECT_THROW(check_targets(t), std::invalid_argument);
  t.tensile.reset();
  t.young = -1.0;
  EXPECT_THROW(check_targets(t), std::invalid_argument);
}

TEST(Tools, BadMaterialFileGivesOneLine) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rj_spec_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.ini")
      << "[particle]\ndensity = 2650\nmodulus = 45GPa\nstiffness_ratio = 2\n";
  const std::string cmd = std::string(RJ_BIN_DIR) +
                          "/rj-specimen --shape box --size 5mm,5mm,5mm --rmin 0.4mm "
                          "--material " +
                          (dir / "bad.ini").string() + " -o " + (dir / "s.vtp").string() + " 2> " +
                          (dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  EXPECT_NE(rc, 0);
  const std::string err = read_file(dir / "err.txt");
  EXPECT_NE(err.find("missing key 'particle.friction'"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.vtp"));
  std::filesystem::remove_all(dir);
}

// A temporary directory per test, and the tools run in it on one thread.
struct ToolDir {
  std::filesystem::path path;
  ToolDir() {
    path = std::filesystem::temp_directory_path() /
           ("rj_spec_tool_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path);
  }
  ~ToolDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  struct Run {
    int code;
    std::string out, err;
  };
  Run run(const std::string& tool, const std::string& args) const {
    const std::string cmd = "cd '" + path.string() + "' && OMP_NUM_THREADS=1 " RJ_BIN_DIR "/" +
                            tool + " " + args + " > '" + (path / "stdout.txt").string() + "' 2> '" +
                            (path / "stderr.txt").string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(path / "stdout.txt"),
            read_file(path / "stderr.txt")};
  }
};

std::vector<std::string> keys_of(const nlohmann::ordered_json& j) {
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  return keys;
}

// The summary was printed into fixed buffers: a joint path of a few hundred characters was cut
// (and the JSON with it). It must come back whole, with every key in its order.
TEST(Tools, SpecimenSummaryKeepsALongJointPath) {
  const ToolDir dir;
  std::filesystem::path deep = dir.path;
  for (char c : {'a', 'b', 'c'}) deep /= std::string(200, c);
  std::filesystem::create_directories(deep);
  const std::filesystem::path joint = deep / ("joint-" + std::string(100, 'j') + ".vtp");
  ASSERT_GT(joint.string().size(), 600u);
  const auto made = dir.run("rj-import", "--synthetic planar --size 10mm,10mm --resolution 1mm "
                                         "-o '" +
                                             joint.string() + "'");
  ASSERT_EQ(made.code, 0) << made.err;
  const auto r = dir.run("rj-specimen", "--shape box --size 4mm,4mm,4mm --rmin 0.4mm "
                                        "--material " +
                                            sample_material + " --joint '" + joint.string() +
                                            "' -q -o s.vtp --summary s.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(read_file(dir.path / "s.json"));
  EXPECT_EQ(keys_of(j), (std::vector<std::string>{"shape",
                                                  "size_m",
                                                  "rmin_m",
                                                  "ratio",
                                                  "seed",
                                                  "particles",
                                                  "porosity",
                                                  "bulk_porosity",
                                                  "target_porosity",
                                                  "coordination",
                                                  "contact_coordination",
                                                  "bonds",
                                                  "floaters_removed",
                                                  "locked_in_stress_pa",
                                                  "target_isotropic_stress_pa",
                                                  "max_bond_gap_m",
                                                  "bond_gap_tolerance_m",
                                                  "steps",
                                                  "genesis_s",
                                                  "joint",
                                                  "joint_offset_m",
                                                  "joint_bonded",
                                                  "smooth_joints",
                                                  "bonded_smooth_joints",
                                                  "bonds_replaced",
                                                  "joint_area_m2",
                                                  "particles_above",
                                                  "particles_below"}));
  EXPECT_EQ(j.at("joint"), joint.string());
  const Model m = load_model(dir.path / "s.vtp");
  ASSERT_TRUE(j.at("particles").is_number_unsigned());
  EXPECT_GT(j.at("particles").get<size_t>(), 0u);
  EXPECT_EQ(j.at("particles").get<size_t>(), m.particles.size());
  EXPECT_EQ(j.at("particles_above").get<size_t>() + j.at("particles_below").get<size_t>(),
            m.particles.size());
  EXPECT_EQ(j.at("shape"), "box");
  EXPECT_EQ(j.at("rmin_m"), 0.0004);
  // At the precision it has always had: 0.36 as "%.6f" prints it.
  EXPECT_EQ(j.at("target_porosity"), 0.36);
}

// A scan with a corner cut off (the 20 x 28 mm surface without its quadrant x > 0, y > 6 mm):
// a specimen centred on it fails before the genesis, naming a point with no surface and the
// largest rectangle there is; placed on that rectangle with --joint-centre it is made, and
// rj-import --crop max cuts the surface to it.
TEST(Tools, SpecimenOnAScanWithACutCornerNamesWhereItFits) {
  const ToolDir dir;
  {
    std::ofstream obj(dir.path / "cut.obj");
    for (int j = 0; j <= 56; ++j)
      for (int i = 0; i <= 40; ++i)
        obj << "v " << -10 + 0.5 * i << ' ' << -14 + 0.5 * j << ' ' << ((i + j) % 2 ? 0.1 : -0.1)
            << '\n'; // rough, with no trend to level away
    for (int j = 0; j < 56; ++j)
      for (int i = 0; i < 40; ++i) {
        if (i >= 20 && j >= 40) continue;
        const int a = j * 41 + i + 1, c = a + 41;
        obj << "f " << a << ' ' << a + 1 << ' ' << c + 1 << "\nf " << a << ' ' << c + 1 << ' ' << c
            << '\n';
      }
  }
  const auto imported = dir.run("rj-import", "cut.obj --units mm -o cut.vtp --report cut.json");
  ASSERT_EQ(imported.code, 0) << imported.err;
  const nlohmann::json rep = nlohmann::json::parse(read_file(dir.path / "cut.json"));
  const double cell = rep["largest_rectangle"]["cell_m"].get<double>();
  const double cx = rep["largest_rectangle"]["centre_m"][0].get<double>();
  const double cy = rep["largest_rectangle"]["centre_m"][1].get<double>();
  EXPECT_NEAR(rep["largest_rectangle"]["size_m"][0].get<double>(), 0.020, 2 * cell);
  EXPECT_NEAR(rep["largest_rectangle"]["size_m"][1].get<double>(), 0.020, 2 * cell);
  // The conditioned surface is centred on its area's centroid: the square's centre is where the
  // cut corner pushes it, below and to the right of the middle.
  EXPECT_LT(cy, -0.002);
  const std::string box = "--shape box --size 16mm,16mm,8mm --rmin 0.8mm --material " +
                          sample_material + " --joint cut.vtp -q -o s.vtp";
  const auto refused = dir.run("rj-specimen", box);
  EXPECT_NE(refused.code, 0);
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_NE(refused.err.find("does not cover the specimen: no surface at ("), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("the largest rectangle the surface covers is"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "s.vtp"));
  std::ostringstream at;
  at.precision(9);
  at << " --joint-centre=" << cx << "," << cy << " --summary s.json";
  const auto placed = dir.run("rj-specimen", box + at.str());
  ASSERT_EQ(placed.code, 0) << placed.err;
  const nlohmann::json s = nlohmann::json::parse(read_file(dir.path / "s.json"));
  EXPECT_NEAR(s["joint_centre_m"][1].get<double>(), cy, 1e-9);
  EXPECT_GT(s["smooth_joints"].get<int>(), 0);
  // --crop max: the square itself, centred on the origin, covered everywhere.
  const auto cropped = dir.run("rj-import", "cut.obj --units mm --crop max -o max.vtp "
                                            "--report max.json");
  ASSERT_EQ(cropped.code, 0) << cropped.err;
  const nlohmann::json mx = nlohmann::json::parse(read_file(dir.path / "max.json"));
  EXPECT_NEAR(mx["largest_rectangle"]["centre_m"][0].get<double>(), 0, 1e-9);
  EXPECT_NEAR(mx["largest_rectangle"]["centre_m"][1].get<double>(), 0, 1e-9);
  EXPECT_NEAR(mx["extent_m"][0].get<double>(), rep["largest_rectangle"]["size_m"][0].get<double>(),
              1e-9);
  const auto on_max = dir.run("rj-specimen", "--shape box --size 16mm,16mm,8mm --rmin 0.8mm "
                                             "--material " +
                                                 sample_material + " --joint max.vtp -q -o m.vtp");
  EXPECT_EQ(on_max.code, 0) << on_max.err;
}

// The tools' JSON keeps the digits printf gave it, and stays JSON where printf wrote "nan".
TEST(Tools, JsonNumbersKeepTheirPrintfDigits) {
  using cli::printed;
  const nlohmann::ordered_json j = {
      {"fixed", printed(0.36000000000000004, 6, std::chars_format::fixed)},
      {"seconds", printed(12.3456789, 3, std::chars_format::fixed)},
      {"general", printed(1295012.3, 4)},
      {"small", printed(1.99018e-4 + 1e-15, 6)},
      {"nan", printed(std::nan(""), 6)},
      {"inf", printed(HUGE_VAL, 6, std::chars_format::fixed)}};
  EXPECT_EQ(j.dump(), "{\"fixed\":0.36,\"seconds\":12.346,\"general\":1295000.0,"
                      "\"small\":0.000199018,\"nan\":null,\"inf\":null}");
}

// rj-bench printed its JSON line with printf: it must parse, one line, keys in their order.
TEST(Tools, BenchPrintsOneJsonLine) {
  const ToolDir dir;
  const auto r = dir.run("rj-bench", "--particles 100 --steps 5 -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(keys_of(j),
            (std::vector<std::string>{
                "particles", "bonds_per_particle", "coordination", "pairs_per_particle", "steps",
                "threads", "genesis_s", "wall_s", "particle_steps_per_s", "peak_rss_bytes",
                "baseline_rss_bytes", "loop_peak_rss_bytes", "loop_bytes_per_particle",
                "neighbor_builds", "cracks", "axial_stress_pa", "ranks"}));
  EXPECT_GT(j.at("particles").get<size_t>(), 50u);
  EXPECT_EQ(j.at("steps"), 5);
  EXPECT_EQ(j.at("threads"), 1);
  EXPECT_EQ(j.at("ranks"), 1); // one process: the model is not cut into slabs
  EXPECT_GT(j.at("bonds_per_particle").get<double>(), 1.0);
  for (const char* bad : {"0", "-1e-7", "0.5", "nan"}) {
    const auto b =
        dir.run("rj-bench", std::string("--particles 100 --steps 5 -q --strain-per-step ") + bad);
    EXPECT_EQ(b.code, 1) << bad;
    EXPECT_NE(b.err.find("--strain-per-step must be above 0 and below 0.01"), std::string::npos)
        << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
  }
}

// The material file, the packing and rj-specimen accepted different porosities (0.2-0.6,
// 0.2-0.9, 0.2-0.6): one bound now (the targets the genesis can jam, pack.hpp), one wording.
TEST(Tools, PorosityBoundsAgreeEverywhere) {
  const std::string good = read_file(sample_material);
  auto with_porosity = [&](const std::string& n) {
    std::string text = good;
    text.replace(text.find("porosity = 0.36"), 15, "porosity = " + n);
    return text;
  };
  for (const char* n : {"0.7", "0.4", "0.2"})
    EXPECT_EQ(message_of(with_porosity(n)),
              std::string("m.ini: genesis.porosity must lie between 0.2 and 0.4, not ") + n);
  EXPECT_EQ(message_of(with_porosity("0.39")), "");
  EXPECT_EQ(message_of(with_porosity("0.21")), "");

  BoxPacking pack;
  pack.porosity = 0.7;
  try {
    pack_box(read_material_file(sample_material).material, pack);
    ADD_FAILURE() << "pack_box accepted porosity 0.7";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "packing: porosity must lie between 0.2 and 0.4, not 0.7");
  }

  const ToolDir dir;
  const auto r = dir.run("rj-specimen", "--shape box --size 4mm,4mm,4mm --rmin 0.4mm --material " +
                                            sample_material + " --porosity 0.7 -o s.vtp");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err, "rj-specimen: error: --porosity must lie between 0.2 and 0.4, not 0.7\n");
  EXPECT_FALSE(std::filesystem::exists(dir.path / "s.vtp"));
}

} // namespace
} // namespace rj
