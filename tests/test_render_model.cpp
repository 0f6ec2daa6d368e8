// Pixel checks of the model colourings (state_scene on a saved model's PolyData): crack discs
// where the cracks are, smooth joints in their state colours, the damaged triangle of the joint
// surface at the top of the colour map, particles by broken bonds and by displacement.
#include <gtest/gtest.h>

#include <cmath>

#include "joint/contact_map.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/scene_renderer.hpp"
#include "render/state_scene.hpp"
#include "state/model_state.hpp"
#include "state/paraview_export.hpp"
#include "test_render_joint_model.hpp"

using namespace rj::render;
using rj::test::grid_x;
using rj::test::grid_y;
using rj::test::kR;

namespace {

constexpr int W = 400, H = 300;

int colour_distance(Rgb a, Rgb b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

struct Drawn {
  Image image;
  Camera camera;
  Scene scene;
  Rgb at(const rj::Vec3& p) const {
    const auto xy = project(camera, {p.x(), p.y(), p.z()}, W, H);
    return image.at(static_cast<int>(xy[0]), static_cast<int>(xy[1]));
  }
};

Drawn draw(const rj::Model& m, const std::string& by, View view = View::top) {
  Drawn d;
  d.scene = state_scene(rj::model_to_polydata(m), {by, std::nullopt});
  const auto bounds = d.scene.bounds();
  d.camera =
      camera_for(view, bounds, static_cast<double>(W) / H, 0.05, right_strip_reserve(d.scene));
  Scene s = d.scene;
  if (view == View::section) s = section(s, section_plane(bounds));
  d.image = render_scene(s, d.camera, W, H);
  // RJ_DUMP=DIR keeps the images, to look at them.
  if (const char* dump = std::getenv("RJ_DUMP"))
    write_png(std::string(dump) + "/" + by + "_" + to_string(view) + "_" +
                  std::to_string(rj::model_to_polydata(m).point_count() + m.cracks.size()) + ".png",
              d.image);
  return d;
}

// Pixels of the right-hand strip (legend, colour bar) close to a colour.
int strip_hits(const Image& img, Rgb colour, int tolerance = 6) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = static_cast<int>(img.width * (1 - kColourBarReserve)); x < img.width; ++x)
      n += colour_distance(img.at(x, y), colour) <= tolerance;
  return n;
}

} // namespace

TEST(RenderModel, ProjectMatchesTheSphereTest) {
  Camera c;
  c.position = {0, 0, 10};
  c.view_up = {0, 1, 0};
  c.parallel_scale = 1.0;
  const auto p = project(c, {0.5, 0.25, 0.0}, 320, 240);
  EXPECT_DOUBLE_EQ(p[0], 160 + 0.5 * 120);
  EXPECT_DOUBLE_EQ(p[1], 120 - 0.25 * 120);
}

TEST(RenderModel, CrackDiscAppearsWhereTheCrackIsInItsModeColour) {
  rj::Model m = rj::test::joint_model();
  m.joint.reset(); // nothing translucent over the background
  const rj::Vec3 tension(grid_x(1), grid_y(1), 0.5e-3), shear(grid_x(4), grid_y(2), 0.5e-3);
  m.cracks.push_back(rj::test::crack_at(tension, rj::CrackMode::tension, 0.8e-3));
  m.cracks.push_back(rj::test::crack_at(shear, rj::CrackMode::shear, 0.8e-3));
  const Drawn d = draw(m, "cracks");
  // Particles are hidden; the frame is still the specimen's.
  ASSERT_TRUE(d.scene.frame.has_value());
  EXPECT_NEAR((*d.scene.frame)[0], -6e-3, 1e-12);
  EXPECT_NEAR((*d.scene.frame)[1], 6e-3, 1e-12);
  EXPECT_TRUE(d.scene.spheres.empty());
  // Facing the camera (normal +z, seen from above) a disc shows its colour exactly.
  EXPECT_LE(colour_distance(d.at(tension), crack_mode_colour(1)), 3);
  EXPECT_LE(colour_distance(d.at(shear), crack_mode_colour(2)), 3);
  EXPECT_LE(colour_distance(d.at(tension + rj::Vec3(0.6e-3, 0, 0)), crack_mode_colour(1)), 3);
  // Beyond the disc's radius, and where no crack is: background.
  EXPECT_EQ(d.at(tension + rj::Vec3(1.0e-3, 0, 0)), (Rgb{0, 0, 0}));
  EXPECT_EQ(d.at(rj::Vec3(grid_x(3), grid_y(3), 0)), (Rgb{0, 0, 0}));
  // The legend holds both mode colours.
  EXPECT_GE(strip_hits(d.image, crack_mode_colour(1), 0), 50);
  EXPECT_GE(strip_hits(d.image, crack_mode_colour(2), 0), 50);
}

TEST(RenderModel, CrackSeenEdgeOnInTheFrontViewIsAThinLine) {
  rj::Model m = rj::test::joint_model();
  m.joint.reset();
  const rj::Vec3 p(grid_x(2), grid_y(1), 0.0);
  // A vertical crack across x: seen from the front (along +y) it faces the camera.
  m.cracks.push_back(rj::test::crack_at(p, rj::CrackMode::tension, 0.8e-3, rj::Vec3::UnitY()));
  const Drawn d = draw(m, "cracks", View::front);
  EXPECT_LE(colour_distance(d.at(p), crack_mode_colour(1)), 3);
  EXPECT_LE(colour_distance(d.at(p + rj::Vec3(0, 0, 0.6e-3)), crack_mode_colour(1)), 3);
  EXPECT_EQ(d.at(p + rj::Vec3(0, 0, 1.1e-3)), (Rgb{0, 0, 0}));
}

TEST(RenderModel, JointStatesInTheirColoursWithALegend) {
  const rj::Model m = rj::test::joint_model();
  const Drawn d = draw(m, "joint-state");
  ASSERT_EQ(d.scene.discs.size(), 1u);
  EXPECT_EQ(d.scene.discs[0].centres.size(), m.smooth_joints.size());
  // Contact points at z = 0, between the two layers; seen from above, each cylinder's cap
  // faces the camera.
  int sliding = 0, open = 0;
  for (size_t k = 0; k < m.smooth_joints.size(); ++k) {
    const rj::Vec3 c = m.particles.x[m.smooth_joints[k].i] + rj::Vec3(0, 0, kR);
    const int state = static_cast<int>(rj::test::state_of_joint(k));
    EXPECT_LE(colour_distance(d.at(c), joint_state_colour(state)), 3) << k;
    EXPECT_LE(colour_distance(d.at(c + rj::Vec3(0.6e-3, 0, 0)), joint_state_colour(state)), 3) << k;
    sliding += state == 2;
    open += state == 0;
  }
  EXPECT_GT(sliding, 0);
  EXPECT_GT(open, 0);
  // Between the cylinders (radius 0.8 mm, 2 mm apart): background.
  EXPECT_EQ(d.at(rj::Vec3(0, 0, 0)), (Rgb{0, 0, 0}));
  for (int s = 0; s < 4; ++s) EXPECT_GE(strip_hits(d.image, joint_state_colour(s), 0), 50) << s;
}

TEST(RenderModel, JointStatesStayVisibleEdgeOnInTheFrontView) {
  // One sliding and one open joint, the rest gone.
  rj::Model m = rj::test::joint_model();
  std::vector<rj::SmoothJoint> kept;
  for (const rj::SmoothJoint& sj : m.smooth_joints)
    if (sj.i == rj::test::particle_at(1, 0, 0) || sj.i == rj::test::particle_at(4, 0, 0))
      kept.push_back(sj);
  ASSERT_EQ(kept.size(), 2u);
  kept[0].state = rj::JointState::sliding;
  kept[1].state = rj::JointState::open;
  m.smooth_joints = kept;
  const Drawn d = draw(m, "joint-state", View::front);
  // Cylinders 0.4 x 0.8 mm high around z = 0: seen from the side, their colours at the
  // contact points (the side faces are lit at an angle, so only the hue is checked).
  auto hue_of = [](Rgb c, Rgb ref) {
    const double s = (c.r + c.g + c.b) / double(ref.r + ref.g + ref.b);
    return std::abs(c.r - s * ref.r) + std::abs(c.g - s * ref.g) + std::abs(c.b - s * ref.b);
  };
  const Rgb a = d.at(rj::Vec3(grid_x(1), grid_y(0), 0)),
            b = d.at(rj::Vec3(grid_x(4), grid_y(0), 0));
  EXPECT_LT(hue_of(a, joint_state_colour(2)), 20) << int(a.r) << "," << int(a.g) << "," << int(a.b);
  EXPECT_LT(hue_of(b, joint_state_colour(0)), 20) << int(b.r) << "," << int(b.g) << "," << int(b.b);
  EXPECT_GT(a.r + a.g + a.b, 100);
  EXPECT_EQ(d.at(rj::Vec3(grid_x(1), grid_y(0), 0.5e-3)), (Rgb{0, 0, 0}));
}

TEST(RenderModel, JointContactColoursEachTriangleByTheWallsAperture) {
  // The upper block's grains over x > 0 lifted 0.1 mm (the walls parted there), the others in
  // place: a triangle is in contact where its patch (two radii in plan) holds no lifted grain.
  rj::Model m = rj::test::joint_model();
  rj::Particles& p = m.particles;
  std::vector<rj::Vec3> lifted;
  for (size_t k = 0; k < p.size(); ++k)
    if (p.side[k] > 0 && p.x[k].x() > 0) {
      p.x[k].z() += 1e-4;
      lifted.push_back(p.x[k]);
    }
  const rj::TriangleMesh& mesh = m.joint->mesh;
  auto centroid = [&](size_t t) -> rj::Vec3 {
    return (mesh.corner(t, 0) + mesh.corner(t, 1) + mesh.corner(t, 2)) / 3.0;
  };
  auto apart = [&](const rj::Vec3& c) {
    for (const rj::Vec3& g : lifted)
      if (std::hypot(g.x() - c.x(), g.y() - c.y()) <= 2 * rj::test::kR) return true;
    return false;
  };
  const rj::ContactMap map = rj::joint_contact_map(m);
  // Only the triangles of the squares at x < -2 mm have no lifted grain in their patches: 4
  // of the 12.
  EXPECT_NEAR(map.ratio(), 1.0 / 3, 1e-12);
  const Drawn d = draw(m, "joint-contact");
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const int expected = apart(centroid(t)) ? 0 : 1;
    EXPECT_EQ(map.state[t], expected) << t;
    EXPECT_LE(colour_distance(d.at(centroid(t)), rj::render::joint_contact_colour(expected)), 4)
        << t;
  }
  ASSERT_EQ(d.scene.legend.size(), 3u);
  EXPECT_EQ(d.scene.legend[0].label, "in contact");
}

TEST(RenderModel, JointDamageMarksTheDamagedTriangle) {
  rj::Model m = rj::test::joint_model();
  const rj::TriangleMesh& mesh = m.joint->mesh;
  auto centroid = [&](size_t t) -> rj::Vec3 {
    return (mesh.corner(t, 0) + mesh.corner(t, 1) + mesh.corner(t, 2)) / 3.0;
  };
  // Three cracks just above and below triangle 7, one on the joint far above triangle 9, one
  // far from the surface (beyond the band of four radii) over triangle 1, and one beyond the
  // footprint by less than the band, which goes to the edge triangle next to it (4: square
  // (2, 0), lower right half).
  const size_t hit = 7, on_joint = 9, edge = 4;
  for (double dz : {0.3e-3, -0.5e-3, 1.0e-3})
    m.cracks.push_back(
        rj::test::crack_at(centroid(hit) + rj::Vec3(0.2e-3, 0, dz), rj::CrackMode::shear));
  m.cracks.push_back(
      rj::test::crack_at(centroid(on_joint) + rj::Vec3(0, 0, 20e-3), rj::CrackMode::tension));
  m.cracks.back().on_joint = true;
  m.cracks.push_back(
      rj::test::crack_at(centroid(1) + rj::Vec3(0, 0, 20e-3), rj::CrackMode::tension));
  m.cracks.push_back(rj::test::crack_at(rj::Vec3(6.5e-3, -3.5e-3, 0), rj::CrackMode::shear));

  const std::vector<int64_t> counts = rj::crack_counts(mesh, m.cracks, 4 * kR);
  ASSERT_EQ(counts.size(), 12u);
  for (size_t t = 0; t < counts.size(); ++t)
    EXPECT_EQ(counts[t], t == hit ? 3 : t == on_joint || t == edge ? 1 : 0) << t;
  const std::vector<double> damage = rj::damage_per_m2(mesh, counts);
  EXPECT_NEAR(damage[hit], 3 / 8e-6, 1e-3);
  EXPECT_NEAR(damage[on_joint], 1 / 8e-6, 1e-3);

  const Drawn d = draw(m, "joint-damage");
  ASSERT_TRUE(d.scene.colour_bar.has_value());
  EXPECT_DOUBLE_EQ(d.scene.colour_bar->min, 0.0);
  EXPECT_NEAR(d.scene.colour_bar->max, 3 / 8e-6, 1e-3);
  const Colormap map = Colormap::sequential();
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Rgb expected = t == hit                     ? map.at(1.0)
                         : t == on_joint || t == edge ? map.at(1.0 / 3.0)
                                                      : map.at(0.0);
    EXPECT_LE(colour_distance(d.at(centroid(t)), expected), 4) << t;
  }
  // The colour bar shows both ends of the map.
  EXPECT_GT(strip_hits(d.image, map.at(0.0)), 20);
  EXPECT_GT(strip_hits(d.image, map.at(1.0)), 20);
}

TEST(RenderModel, DamageColoursParticlesByBrokenBonds) {
  rj::Model m = rj::test::joint_model();
  // Seen from above: the upper layer. Particle (1,1) has two broken bonds, (2,1) one.
  const uint32_t a = rj::test::particle_at(1, 1, 1), b = rj::test::particle_at(2, 1, 1),
                 c = rj::test::particle_at(1, 2, 1);
  auto crack = [&](uint32_t i, uint32_t j) {
    rj::Crack k =
        rj::test::crack_at(0.5 * (m.particles.x[i] + m.particles.x[j]), rj::CrackMode::tension);
    k.id_i = m.particles.id[i];
    k.id_j = m.particles.id[j];
    m.cracks.push_back(k);
  };
  crack(a, b);
  crack(a, c);
  const Drawn d = draw(m, "damage");
  const Colormap map = Colormap::sequential();
  EXPECT_DOUBLE_EQ(d.scene.colour_bar->max, 2.0);
  // Sphere tops face the headlight: their colour exactly.
  EXPECT_LE(colour_distance(d.at(m.particles.x[a]), map.at(1.0)), 6);
  EXPECT_LE(colour_distance(d.at(m.particles.x[b]), map.at(0.5)), 6);
  EXPECT_LE(colour_distance(d.at(m.particles.x[rj::test::particle_at(4, 2, 1)]), map.at(0.0)), 6);
}

TEST(RenderModel, DisplacementColoursByMagnitude) {
  rj::Model m = rj::test::joint_model();
  const uint32_t moved = rj::test::particle_at(3, 2, 1);
  m.particles.x0[moved] -= rj::Vec3(3e-4, 4e-4, 0); // |u| = 0.5 mm
  const Drawn d = draw(m, "displacement");
  EXPECT_EQ(d.scene.colour_bar->title, "|displacement_m|");
  EXPECT_NEAR(d.scene.colour_bar->max, 5e-4, 1e-12);
  const Colormap map = Colormap::sequential();
  EXPECT_LE(colour_distance(d.at(m.particles.x[moved]), map.at(1.0)), 6);
  EXPECT_LE(colour_distance(d.at(m.particles.x[rj::test::particle_at(0, 0, 1)]), map.at(0.0)), 6);
}

TEST(RenderModel, ModelColouringsNeedAModelState) {
  rj::vtk::PolyData plain;
  plain.points = {0, 0, 0};
  plain.verts.connectivity = {0};
  plain.verts.offsets = {1};
  plain.point_data.push_back({"radius_m", 1, std::vector<double>{1e-3}});
  for (const char* by : {"damage", "joint-state", "joint-damage", "cracks"}) {
    try {
      state_scene(plain, {by, std::nullopt});
      ADD_FAILURE() << by << " drew a file without model arrays";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("array"), std::string::npos) << e.what();
    }
  }
}

TEST(RenderModel, NoCracksYetGivesAnEmptyFrameNotAnError) {
  const rj::Model m = rj::test::joint_model();
  rj::Model no_joint = m;
  no_joint.joint.reset();
  const Drawn d = draw(no_joint, "cracks");
  EXPECT_FALSE(d.scene.has_geometry());
  int lit = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < static_cast<int>(W * (1 - kColourBarReserve)); ++x)
      lit += !(d.image.at(x, y) == Rgb{0, 0, 0});
  // Only the scale bar and its label.
  EXPECT_LT(lit, W * H / 50);
}

TEST(RenderModel, SectionKeepsTheJointsOfTheParticlesItCuts) {
  // The plane y = 0 lies 1 mm from the rows at y = -1 and +1 mm and 3 mm from the outer rows:
  // the section keeps the 12 joints of the two inner rows (within a particle diameter), whole.
  const rj::Model m = rj::test::joint_model();
  const Scene scene = state_scene(rj::model_to_polydata(m), {"joint-state", std::nullopt});
  const Scene cut = section(scene, section_plane(scene.bounds()));
  ASSERT_EQ(cut.discs.size(), 1u);
  EXPECT_EQ(cut.discs[0].centres.size(), 12u);
  for (const Vec3& c : cut.discs[0].centres) EXPECT_NEAR(std::abs(c[1]), 1e-3, 1e-12);
  const Drawn d = draw(m, "joint-state", View::section);
  // Seen along +y the row at y = -1 mm is in front, uncut: the cylinder's side in its colour.
  for (int i = 0; i < rj::test::kNx; ++i) {
    const size_t k = static_cast<size_t>(rj::test::kNx + i); // joints of row j = 1
    const Rgb c = d.at(rj::Vec3(grid_x(i), grid_y(1), 0.0));
    const Rgb ref = joint_state_colour(static_cast<int>(rj::test::state_of_joint(k)));
    const double s = (c.r + c.g + c.b) / double(ref.r + ref.g + ref.b);
    EXPECT_GT(s, 0.3) << i;
    EXPECT_LT(std::abs(c.r - s * ref.r) + std::abs(c.g - s * ref.g) + std::abs(c.b - s * ref.b), 20)
        << i;
  }
}
