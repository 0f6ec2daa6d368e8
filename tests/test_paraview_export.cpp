// The ParaView companions of a model state, read back with VTK's own XML reader (what ParaView
// uses): the named arrays, their values, and the counts of points and cells; the per-part
// collections; rj-render --export-paraview.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>
#pragma GCC diagnostic pop

#include "state/model_state.hpp"
#include "state/paraview_export.hpp"
#include "test_render_joint_model.hpp"

namespace fs = std::filesystem;
using rj::test::kR;

namespace {

class ParaviewExport : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("rj_paraview_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
    model = rj::test::joint_model();
    model.walls.push_back(rj::Wall::rectangle("top", rj::Vec3(0, 0, 3e-3), -rj::Vec3::UnitZ(),
                                              rj::Vec3::UnitX(), 7e-3, 5e-3));
    model.walls.back().force = rj::Vec3(0, 0, 70.0);
    model.walls.push_back(rj::Wall::plane("floor", rj::Vec3(0, 0, -3e-3), rj::Vec3::UnitZ()));
    // Two cracks over triangle 0 (square (0, 0), lower right half), one over triangle 11.
    for (const rj::Vec3& p : {rj::Vec3(-3e-3, -3.5e-3, 0.2e-3), rj::Vec3(-2.5e-3, -3e-3, -0.2e-3),
                              rj::Vec3(5e-3, 3.5e-3, 0.0)}) {
      model.cracks.push_back(rj::test::crack_at(p, rj::CrackMode::tension, 0.7e-3));
      model.cracks.back().id_i = 3;
      model.cracks.back().id_j = 4;
      model.cracks.back().step = 42;
    }
    model.cracks.back().mode = rj::CrackMode::shear;
    model.cracks.back().on_joint = true;
  }
  void TearDown() override { fs::remove_all(dir); }

  fs::path dir;
  rj::Model model;
};

vtkSmartPointer<vtkPolyData> read_with_vtk(const fs::path& file) {
  EXPECT_TRUE(fs::exists(file)) << file;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0u) << file;
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  return out;
}

vtkDataArray* cell_array(vtkPolyData* pd, const char* name, int components) {
  vtkDataArray* a = pd->GetCellData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  if (!a) return nullptr;
  EXPECT_EQ(a->GetNumberOfComponents(), components) << name;
  EXPECT_EQ(a->GetNumberOfTuples(), pd->GetNumberOfCells()) << name;
  return a;
}

} // namespace

TEST_F(ParaviewExport, CompanionsReadBackWithVtkWithTheirArraysAndCounts) {
  const auto files = rj::paraview::write_companions(dir / "frame_0001.vtp", model);
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[0], dir / "frame_0001.bonds.vtp");
  EXPECT_EQ(files[4], dir / "frame_0001.surface.vtp");

  // Bonds: 4 rows of 5 in the lower layer, lines between the 24 lower particles.
  {
    auto pd = read_with_vtk(files[0]);
    EXPECT_EQ(pd->GetNumberOfLines(), 20);
    EXPECT_EQ(pd->GetNumberOfCells(), 20);
    EXPECT_EQ(pd->GetNumberOfPoints(), 24);
    vtkDataArray* fn = cell_array(pd, "normal_force_N", 1);
    cell_array(pd, "shear_force_N", 3);
    cell_array(pd, "bending_moment_N_m", 3);
    cell_array(pd, "twist_moment_N_m", 1);
    cell_array(pd, "tensile_strength_Pa", 1);
    cell_array(pd, "shear_strength_Pa", 1);
    vtkDataArray* mode = cell_array(pd, "broken_mode", 1);
    ASSERT_TRUE(fn && mode);
    for (vtkIdType k = 0; k < 20; ++k) {
      EXPECT_DOUBLE_EQ(fn->GetTuple1(k), model.bonds[k].normal_force);
      EXPECT_EQ(mode->GetTuple1(k), static_cast<int>(model.bonds[k].broken));
    }
    // Each line joins the right particle centres.
    vtkNew<vtkIdList> ids;
    pd->GetCellPoints(7, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 2);
    double p[3];
    pd->GetPoint(ids->GetId(1), p);
    const rj::Vec3& expected = model.particles.x[model.bonds[7].j];
    EXPECT_DOUBLE_EQ(p[0], expected.x());
    EXPECT_DOUBLE_EQ(p[2], expected.z());
    vtkDataArray* radius = pd->GetPointData()->GetArray("radius_m");
    ASSERT_NE(radius, nullptr);
    EXPECT_DOUBLE_EQ(radius->GetTuple1(0), kR);
    ASSERT_NE(pd->GetPointData()->GetArray("id"), nullptr);
  }
  // Smooth joints: one per column, lines from the lower to the upper particle.
  {
    auto pd = read_with_vtk(files[1]);
    EXPECT_EQ(pd->GetNumberOfLines(), 24);
    EXPECT_EQ(pd->GetNumberOfPoints(), 48);
    vtkDataArray* state = cell_array(pd, "state", 1);
    vtkDataArray* normal = cell_array(pd, "normal", 3);
    vtkDataArray* fn = cell_array(pd, "normal_force_N", 1);
    cell_array(pd, "shear_force_N", 3);
    cell_array(pd, "dilation_m", 1);
    vtkDataArray* bonded = cell_array(pd, "bonded", 1);
    cell_array(pd, "broken_mode", 1);
    cell_array(pd, "tensile_strength_Pa", 1);
    cell_array(pd, "shear_strength_Pa", 1);
    ASSERT_TRUE(state && normal && fn && bonded);
    int sliding = 0, open = 0;
    for (vtkIdType k = 0; k < 24; ++k) {
      EXPECT_EQ(state->GetTuple1(k), static_cast<int>(model.smooth_joints[k].state));
      EXPECT_DOUBLE_EQ(normal->GetComponent(k, 2), 1.0);
      EXPECT_DOUBLE_EQ(fn->GetTuple1(k), model.smooth_joints[k].normal_force);
      EXPECT_EQ(bonded->GetTuple1(k), model.smooth_joints[k].bonded ? 1 : 0);
      sliding += state->GetTuple1(k) == 2;
      open += state->GetTuple1(k) == 0;
    }
    EXPECT_EQ(sliding, 6);
    EXPECT_EQ(open, 6);
  }
  // Cracks: one 16-sided polygon each, of the crack's radius around its position.
  {
    auto pd = read_with_vtk(files[2]);
    EXPECT_EQ(pd->GetNumberOfPolys(), 3);
    EXPECT_EQ(pd->GetNumberOfPoints(), 3 * rj::paraview::kCrackDiscSides);
    vtkDataArray* mode = cell_array(pd, "mode", 1);
    vtkDataArray* size = cell_array(pd, "size_m", 1);
    cell_array(pd, "normal", 3);
    vtkDataArray* on_joint = cell_array(pd, "on_joint", 1);
    cell_array(pd, "time_s", 1);
    vtkDataArray* step = cell_array(pd, "step", 1);
    cell_array(pd, "particle_ids", 2);
    ASSERT_TRUE(mode && size && on_joint && step);
    EXPECT_EQ(mode->GetTuple1(0), 1);
    EXPECT_EQ(mode->GetTuple1(2), 2);
    EXPECT_EQ(on_joint->GetTuple1(2), 1);
    EXPECT_EQ(step->GetTuple1(1), 42);
    EXPECT_DOUBLE_EQ(size->GetTuple1(1), 0.7e-3);
    double p[3];
    pd->GetPoint(rj::paraview::kCrackDiscSides + 5, p); // a rim point of crack 1
    const rj::Vec3 d = rj::Vec3(p[0], p[1], p[2]) - model.cracks[1].position;
    EXPECT_NEAR(d.norm(), 0.7e-3, 1e-12);
    EXPECT_NEAR(d.z(), 0.0, 1e-15);
  }
  // Walls: one quad each; the infinite floor spans the particles.
  {
    auto pd = read_with_vtk(files[3]);
    EXPECT_EQ(pd->GetNumberOfPolys(), 2);
    EXPECT_EQ(pd->GetNumberOfPoints(), 8);
    vtkDataArray* stress = cell_array(pd, "normal_stress_Pa", 1);
    cell_array(pd, "normal", 3);
    cell_array(pd, "force_N", 3);
    cell_array(pd, "velocity_m_per_s", 3);
    vtkDataArray* finite = cell_array(pd, "finite", 1);
    cell_array(pd, "contacts", 1);
    ASSERT_TRUE(stress && finite);
    // 70 N pushing the downward-facing top wall up, over 14 x 10 mm.
    EXPECT_NEAR(stress->GetTuple1(0), 70.0 / 140e-6, 1e-6);
    EXPECT_EQ(finite->GetTuple1(0), 1);
    EXPECT_EQ(finite->GetTuple1(1), 0);
    double p[3];
    pd->GetPoint(0, p);
    EXPECT_NEAR(p[0], -7e-3, 1e-15);
    EXPECT_NEAR(p[2], 3e-3, 1e-15);
    for (int k = 4; k < 8; ++k) {
      pd->GetPoint(k, p);
      EXPECT_NEAR(p[2], -3e-3, 1e-15);
      EXPECT_GT(std::hypot(p[0], p[1]), 12e-3);
    }
    vtkDataArray* names = pd->GetFieldData()->GetArray("wall_names");
    ASSERT_NE(names, nullptr);
    std::string text;
    for (vtkIdType k = 0; k < names->GetNumberOfTuples(); ++k)
      text.push_back(static_cast<char>(names->GetTuple1(k)));
    EXPECT_EQ(text, "top\nfloor\n");
  }
  // Joint surface: 12 triangles; two cracks on triangle 0, one on triangle 11.
  {
    auto pd = read_with_vtk(files[4]);
    EXPECT_EQ(pd->GetNumberOfPolys(), 12);
    EXPECT_EQ(pd->GetNumberOfPoints(), 12);
    vtkDataArray* damage = cell_array(pd, "damage_per_m2", 1);
    vtkDataArray* count = cell_array(pd, "crack_count", 1);
    vtkDataArray* area = cell_array(pd, "area_m2", 1);
    ASSERT_TRUE(damage && count && area);
    for (vtkIdType t = 0; t < 12; ++t) {
      const int expected = t == 0 ? 2 : t == 11 ? 1 : 0;
      EXPECT_EQ(count->GetTuple1(t), expected) << t;
      EXPECT_NEAR(area->GetTuple1(t), 8e-6, 1e-18);
      EXPECT_NEAR(damage->GetTuple1(t), expected / 8e-6, 1e-6) << t;
    }
  }
}

TEST_F(ParaviewExport, StateFileItselfOpensInVtkWithParticleArrays) {
  const fs::path state = dir / "state.vtp";
  rj::save_model(state, model);
  auto pd = read_with_vtk(state);
  EXPECT_EQ(pd->GetNumberOfPoints(), 48);
  EXPECT_EQ(pd->GetNumberOfVerts(), 48);
  for (const char* name :
       {"radius_m", "id", "side", "displacement_m", "velocity_m_per_s", "joint_distance_m"})
    EXPECT_NE(pd->GetPointData()->GetArray(name), nullptr) << name;
  vtkDataArray* states = pd->GetFieldData()->GetArray("smooth_joint_state");
  ASSERT_NE(states, nullptr);
  EXPECT_EQ(states->GetNumberOfTuples(), 24);
}

TEST_F(ParaviewExport, EmptyPartsAreStillValidFiles) {
  rj::Model bare;
  bare.particles.add(rj::Vec3::Zero(), kR, 2650.0);
  const auto files = rj::paraview::write_companions(dir / "bare", bare);
  for (const fs::path& f : files) {
    auto pd = read_with_vtk(f);
    EXPECT_EQ(pd->GetNumberOfCells(), 0) << f;
  }
  auto surface = read_with_vtk(files[4]);
  EXPECT_NE(surface->GetCellData()->GetArray("damage_per_m2"), nullptr);
}

TEST_F(ParaviewExport, OneCollectionPerPartWithRelativeFiles) {
  std::vector<rj::paraview::CompanionFrame> frames;
  fs::create_directories(dir / "frames");
  for (int k = 0; k < 3; ++k) {
    model.time = 0.5 * k;
    const fs::path stem = dir / "frames" / ("f_" + std::to_string(k));
    rj::paraview::write_companions(stem, model);
    frames.push_back({model.time, stem});
  }
  const auto pvds = rj::paraview::write_companion_collections(dir / "run", frames);
  ASSERT_EQ(pvds.size(), 5u);
  EXPECT_EQ(pvds[1], dir / "run.joints.pvd");
  for (size_t p = 0; p < pvds.size(); ++p) {
    const auto entries = rj::vtk::read_pvd(pvds[p]);
    ASSERT_EQ(entries.size(), 3u);
    EXPECT_DOUBLE_EQ(entries[2].time, 1.0);
    EXPECT_EQ(entries[2].file, std::string("frames/f_2.") + rj::paraview::kParts[p] + ".vtp");
    EXPECT_TRUE(fs::exists(dir / entries[2].file));
  }
}

TEST_F(ParaviewExport, RjRenderExportsCompanionsOfAStateAndARun) {
  const fs::path state = dir / "state_000100.vtp";
  rj::save_model(state, model);
  const fs::path out = dir / "pv";
  const std::string cmd = std::string(RJ_BIN_DIR) + "/rj-render " + state.string() +
                          " --export-paraview " + out.string() + " 2>" + (dir / "err").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* part : rj::paraview::kParts) {
    const fs::path f = out / (std::string("state_000100.") + part + ".vtp");
    EXPECT_GT(read_with_vtk(f)->GetNumberOfPoints(), 0) << f;
  }
  // A run: the companions of each frame and one .pvd per part, plus the images.
  rj::save_model(dir / "state_000200.vtp", model);
  rj::vtk::write_pvd(dir / "run.pvd", {{0.0, "state_000100.vtp"}, {1.0, "state_000200.vtp"}});
  const std::string run = std::string(RJ_BIN_DIR) + "/rj-render " + (dir / "run.pvd").string() +
                          " -o " + (dir / "png").string() +
                          " --color joint-state --width 200 --height 150 --export-paraview " +
                          (dir / "pv2").string() + " 2>" + (dir / "err").string();
  ASSERT_EQ(std::system(run.c_str()), 0);
  const auto entries = rj::vtk::read_pvd(dir / "pv2" / "run.surface.pvd");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1].file, "state_000200.surface.vtp");
  EXPECT_EQ(read_with_vtk(dir / "pv2" / entries[1].file)->GetNumberOfPolys(), 12);
  EXPECT_TRUE(fs::exists(dir / "png" / "state_000200.png"));
  // Companions beside the frames, with their collections in the run directory: the run's own
  // .pvd is still the one rj-render takes for the directory.
  const std::string beside = std::string(RJ_BIN_DIR) + "/rj-render " + dir.string() +
                             " --export-paraview " + dir.string() + " 2>" + (dir / "err").string();
  ASSERT_EQ(std::system(beside.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "run.joints.pvd"));
  EXPECT_TRUE(fs::exists(dir / "state_000200.joints.vtp"));
  const std::string again = std::string(RJ_BIN_DIR) + "/rj-render " + dir.string() + " -o " +
                            (dir / "png2").string() + " --width 64 --height 48 2>" +
                            (dir / "err").string();
  ASSERT_EQ(std::system(again.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "png2" / "state_000100.png"));
  EXPECT_FALSE(fs::exists(dir / "png2" / "state_000100.joints.png"));
}

// A curved jaw is drawn as one polygon on its own surface: every point at zero distance from
// it, within its arc, the arc's two ends at its edges.
TEST(ParaviewExportJaw, JawPolygonLiesOnItsSurface) {
  rj::Model model = rj::test::joint_model();
  const double radius = 7.5e-3, half_angle = 0.5;
  model.walls.push_back(rj::Wall::jaw("jaw", rj::Vec3(0, 0, -3e-3), rj::Vec3::UnitZ(),
                                      rj::Vec3::UnitY(), radius, half_angle));
  const rj::vtk::PolyData d = rj::paraview::walls_polydata(model);
  ASSERT_EQ(d.polys.offsets.size(), 1u);
  ASSERT_GE(d.point_count(), 8u);
  const rj::Wall& jaw = model.walls[0];
  const rj::Vec3 axis = jaw.point + radius * jaw.normal;
  double widest = 0.0;
  for (size_t k = 0; k < d.point_count(); ++k) {
    const rj::Vec3 p(d.points[3 * k], d.points[3 * k + 1], d.points[3 * k + 2]);
    EXPECT_NEAR(jaw.distance(p), 0.0, 1e-12);
    EXPECT_TRUE(jaw.covers(p, 1e-9));
    widest = std::max(widest, std::abs(std::atan2(p.x() - axis.x(), axis.z() - p.z())));
  }
  EXPECT_NEAR(widest, half_angle, 1e-12);
}
