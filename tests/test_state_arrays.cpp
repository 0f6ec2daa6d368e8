// The state file's array table (src/state/state_arrays.hpp) is what the writer writes, what the
// reader needs, and what docs/state-format.md documents.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>

#include "model_fixtures.hpp"
#include "procedure/bonding.hpp"
#include "procedure/insert_joint.hpp"
#include "solve/cycle.hpp"
#include "state/model_state.hpp"
#include "state/state_arrays.hpp"
#include "surface/synthetic.hpp"

namespace rj {
namespace {

namespace A = state_array;

std::string type_name(const vtk::DataArray& a) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if constexpr (std::is_same_v<T, float>)
          return "Float32";
        else
          return std::string(A::vtk_type_name<T>());
      },
      a.values);
}

// A model with one of everything a state can hold: bonds, a saw-tooth joint and its smooth
// joints, a wall, a crack, a load, an energy budget and live neighbour lists.
const Model& everything() {
  static const Model model = [] {
    Material mat = test::stiff_rock();
    mat.smooth_joint.normal_stiffness = 1e12;
    mat.smooth_joint.shear_stiffness = 1e12;
    mat.smooth_joint.friction = 0.6;
    const double r = 5e-4;
    Model m = test::bonded_lattice(8, 4, 8, r, mat);
    SyntheticSpec saw;
    saw.kind = SyntheticKind::sawtooth;
    saw.length = 0.012;
    saw.width = 0.006;
    saw.resolution = 5e-4;
    saw.wavelength = 0.004;
    saw.angle = 15.0 * std::numbers::pi / 180.0;
    insert_joint(m, make_synthetic_surface(saw), JointInsertion{});
    m.walls.push_back(Wall::plane("base", Vec3(0, 0, 1e-3 * r), Vec3::UnitZ()));
    m.walls.back().friction = 0.5;
    invalidate_neighbors(m);
    m.loads.push_back({3, Vec3(0, 0, -1e-3), Vec3::Zero()});
    m.energy.on = true;
    m.particles.v[5] = Vec3(0.01, 0, 0);
    cycle(m, 10);
    // A wall contact carrying shear: the stiff contacts bounce the layer off the base within
    // the few steps, so its history is set.
    m.interactions.wall_contacts.at(0).contact.shear_force = Vec3(1e-3, 0, 0);
    Crack c;
    c.position = Vec3(1e-3, 1e-3, 2e-3);
    c.normal = Vec3::UnitZ();
    c.size = r, c.step = 4, c.id_i = 1, c.id_j = 2, c.mode = CrackMode::tension;
    m.cracks.push_back(c);
    return m;
  }();
  return model;
}

std::string load_error(const vtk::PolyData& d) {
  try {
    model_from_polydata(d, "state.vtp");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(StateArrays, TheWriterWritesExactlyTheTableInItsOrder) {
  const vtk::PolyData d = model_to_polydata(everything());
  std::vector<const vtk::DataArray*> written;
  for (const auto& a : d.point_data) written.push_back(&a);
  for (const auto& a : d.field_data) written.push_back(&a);
  const std::vector<A::Row> table = A::table();
  ASSERT_EQ(written.size(), table.size());
  for (size_t k = 0; k < table.size(); ++k) {
    const A::Row& row = table[k];
    const vtk::DataArray& a = *written[k];
    EXPECT_EQ(a.name, row.name);
    EXPECT_EQ(type_name(a), row.type) << row.name;
    EXPECT_EQ(a.components, row.components) << row.name;
    EXPECT_EQ(k < d.point_data.size(), row.holder == A::Holder::point) << row.name;
    EXPECT_GT(a.size(), 0u) << row.name << " is empty: the fixture should fill every array";
  }
  std::set<std::string_view> names;
  for (const A::Row& row : table) EXPECT_TRUE(names.insert(row.name).second) << row.name;
}

// Without a required array the reader stops with one line naming it; without an optional one
// it loads, with the model's default in its place. An array of a group (the smooth joints, the
// joint surface) is needed while the group's head is there, and not once it has gone too.
TEST(StateArrays, TheReaderNeedsTheRequiredArraysAndOnlyThose) {
  const vtk::PolyData full = model_to_polydata(everything());
  ASSERT_EQ(load_error(full), "no error");
  auto without = [&](std::vector<std::string_view> names) {
    vtk::PolyData d = full;
    for (auto* holder : {&d.point_data, &d.field_data})
      std::erase_if(*holder, [&](const vtk::DataArray& a) {
        return std::find(names.begin(), names.end(), a.name) != names.end();
      });
    return load_error(d);
  };
  for (const A::Row& row : A::table()) {
    const std::string msg = without({row.name});
    if (row.presence == A::Presence::required || !row.required_with.empty()) {
      EXPECT_NE(msg.find(std::string(row.name)), std::string::npos) << row.name << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_EQ(msg.rfind("state.vtp: ", 0), 0u) << msg;
    } else {
      EXPECT_EQ(msg, "no error") << "without " << row.name;
    }
    if (!row.required_with.empty()) {
      EXPECT_EQ(without({row.name, row.required_with}), "no error")
          << "without " << row.name << " and " << row.required_with;
    }
  }
}

// A width the table does not give is refused, naming the array.
TEST(StateArrays, TheReaderChecksEachArraysWidth) {
  const vtk::PolyData full = model_to_polydata(everything());
  for (const A::Row& row : A::table()) {
    if (row.name == A::displacement.name) continue; // written for ParaView, never read
    vtk::PolyData d = full;
    auto& holder = row.holder == A::Holder::point ? d.point_data : d.field_data;
    for (auto& a : holder)
      if (a.name == row.name) a.components = row.components + 1;
    EXPECT_NE(load_error(d).find(std::string(row.name)), std::string::npos) << row.name;
  }
}

// docs/state-format.md has one table row per array: name, holder, type, components, and
// whether a reader needs it.
TEST(StateArrays, TheFormatPageListsTheTable) {
  std::ifstream in(std::string(RJ_SOURCE_DIR) + "/docs/state-format.md");
  ASSERT_TRUE(in) << "docs/state-format.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::regex row_re(
      R"(^\| `([A-Za-z0-9_]+)` \| (point|field) \| (Float64|Int64|Int32|UInt64|UInt8) \| (\d+) \| (yes|no|with `[a-z_]+`) \|)");
  std::map<std::string, std::string> documented;
  std::string line;
  while (std::getline(text, line)) {
    std::smatch m;
    if (std::regex_search(line, m, row_re))
      documented[m[1]] = std::string(m[2]) + " " + std::string(m[3]) + " " + std::string(m[4]) +
                         " " + std::string(m[5]);
  }
  const auto table = A::table();
  EXPECT_EQ(documented.size(), table.size());
  for (const A::Row& row : table) {
    const std::string expected =
        std::string(row.holder == A::Holder::point ? "point" : "field") + " " +
        std::string(row.type) + " " + std::to_string(row.components) + " " +
        (row.presence == A::Presence::required ? std::string("yes")
         : row.required_with.empty()           ? std::string("no")
                                               : "with `" + std::string(row.required_with) + "`");
    EXPECT_EQ(documented[std::string(row.name)], expected) << row.name;
  }
}

} // namespace
} // namespace rj
