#include "render/state_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "contact/smooth_joint.hpp"
#include "joint/contact_map.hpp"
#include "joint/damage.hpp"
#include "joint/joint_surface.hpp"
#include "state/model_state.hpp"
#include "state/state_arrays.hpp"

namespace rj::render {

namespace {

// The colour of surfaces and particles when nothing is mapped: light enough to show shading.
constexpr Rgb kPlain{200, 200, 200};

const std::string radius_name(state_array::radius.name);

std::vector<double> as_doubles(const vtk::DataArray& a) {
  return std::visit(
      [](const auto& v) {
        std::vector<double> out(v.begin(), v.end());
        return out;
      },
      a.values);
}

std::string names(const std::vector<vtk::DataArray>& arrays) {
  std::string known;
  for (const auto& p : arrays) known += (known.empty() ? "" : ", ") + p.name;
  return known.empty() ? "none" : known;
}

void check_size(const vtk::DataArray& a, size_t tuples, const char* kind, const char* items) {
  if (a.components < 1 || a.tuples() != tuples ||
      a.size() != a.tuples() * static_cast<size_t>(a.components))
    throw std::runtime_error(std::string(kind) + " array '" + a.name + "' has " +
                             std::to_string(a.tuples()) + " tuples for " + std::to_string(tuples) +
                             " " + items);
}

const vtk::DataArray& point_array_sized(const vtk::PolyData& state, const std::string& name) {
  const vtk::DataArray* a = state.find_point_array(name);
  if (!a)
    throw std::runtime_error("no point array '" + name +
                             "' (the file has: " + names(state.point_data) + ")");
  check_size(*a, state.point_count(), "point", "points");
  return *a;
}

// Per-cell values for the cells of one kind (first = index of their first cell in the file's
// cell order: verts, lines, polys): the cell array of that name, else the point array averaged
// over each cell's points.
std::vector<double> cell_values(const vtk::PolyData& state, const vtk::CellArray& cells,
                                size_t first, const std::string& name) {
  const size_t total = state.verts.size() + state.lines.size() + state.polys.size();
  const size_t n = cells.size();
  if (const vtk::DataArray* c = state.find_cell_array(name)) {
    check_size(*c, total, "cell", "cells");
    const std::vector<double> all = scalar_values(*c);
    return {all.begin() + static_cast<std::ptrdiff_t>(first),
            all.begin() + static_cast<std::ptrdiff_t>(first + n)};
  }
  const vtk::DataArray* p = state.find_point_array(name);
  if (!p)
    throw std::runtime_error("no cell or point array '" + name +
                             "' (the file has cell arrays: " + names(state.cell_data) +
                             "; point arrays: " + names(state.point_data) + ")");
  check_size(*p, state.point_count(), "point", "points");
  const std::vector<double> at_points = scalar_values(*p);
  std::vector<double> out(n);
  int64_t begin = 0;
  for (size_t k = 0; k < n; ++k) {
    const int64_t end = cells.offsets[k];
    double sum = 0.0;
    for (int64_t j = begin; j < end; ++j)
      sum += at_points[static_cast<size_t>(cells.connectivity[static_cast<size_t>(j)])];
    out[k] = end > begin ? sum / static_cast<double>(end - begin) : NAN;
    begin = end;
  }
  return out;
}

// min_points: the fewest points a cell of this kind can be drawn with. The VTK reader accepts
// empty cells (an offset equal to the previous one), and the colouring reads each polygon's
// first point, so a polygon the mesh cannot draw is refused here, before anything indexes it.
// first_cell: the index of the first cell of this kind in the file's cell order (verts, lines,
// polys), which is the index ParaView shows.
void check_cells(const vtk::CellArray& cells, size_t points, const char* kind, int64_t min_points,
                 size_t first_cell) {
  int64_t begin = 0;
  for (size_t k = 0; k < cells.offsets.size(); ++k) {
    const int64_t end = cells.offsets[k];
    if (end < begin || end > static_cast<int64_t>(cells.connectivity.size()))
      throw std::runtime_error(std::string(kind) + " offsets do not match their connectivity");
    if (end - begin < min_points)
      throw std::runtime_error(std::string(kind) + " " + std::to_string(k) + " (cell " +
                               std::to_string(first_cell + k) + " of the file) has " +
                               std::to_string(end - begin) + " points; a " + kind +
                               " needs at least " + std::to_string(min_points));
    begin = end;
  }
  for (int64_t id : cells.connectivity)
    if (id < 0 || static_cast<size_t>(id) >= points)
      throw std::runtime_error(std::string(kind) + " point index " + std::to_string(id) +
                               " out of range");
}

Rgb side_colour(double side) {
  return side < 0 ? categorical(0) : side > 0 ? categorical(1) : Colormap::nan_colour();
}

// A field array of a model state, as doubles, with the expected number of components.
std::vector<double> field_values(const vtk::PolyData& state, const std::string& name, int comps,
                                 const std::string& why) {
  const vtk::DataArray* a = state.find_field_array(name);
  if (!a)
    throw std::runtime_error("no field array '" + name + "' (" + why +
                             "; is it a model state from rj::save_model?)");
  if (a->components != comps || a->size() != a->tuples() * static_cast<size_t>(comps))
    throw std::runtime_error("field array '" + name + "' has " + std::to_string(a->components) +
                             " components, expected " + std::to_string(comps));
  return as_doubles(*a);
}

void check_tuples(const std::vector<double>& values, int comps, size_t n, const std::string& name) {
  if (values.size() != n * static_cast<size_t>(comps))
    throw std::runtime_error("field array '" + name + "' has " +
                             std::to_string(values.size() / comps) + " tuples, expected " +
                             std::to_string(n));
}

// The same for an array of the state table: its name and width come from the entry.
template <class T, int C>
std::vector<double> field_values(const vtk::PolyData& state, const state_array::Array<T, C>& a,
                                 const std::string& why) {
  return field_values(state, std::string(a.name), C, why);
}
template <class T, int C>
std::vector<double> field_values(const vtk::PolyData& state, const state_array::Array<T, C>& a,
                                 size_t n, const std::string& why) {
  std::vector<double> v = field_values(state, a, why);
  check_tuples(v, C, n, std::string(a.name));
  return v;
}

// The particles of a state: centres and radii (empty when the file has none).
struct StateParticles {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::optional<std::array<double, 6>> bounds() const {
    if (centres.empty()) return std::nullopt;
    std::array<double, 6> b{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < centres.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        b[2 * a] = std::min(b[2 * a], centres[i][a] - radii[i]);
        b[2 * a + 1] = std::max(b[2 * a + 1], centres[i][a] + radii[i]);
      }
    return b;
  }
};

StateParticles particles_of(const vtk::PolyData& state) {
  StateParticles p;
  if (state.point_count() == 0 || !state.find_point_array(radius_name)) return p;
  const vtk::DataArray& radius = point_array_sized(state, radius_name);
  if (radius.components != 1)
    throw std::runtime_error("point array 'radius_m' must have one component");
  p.radii = as_doubles(radius);
  p.centres.resize(state.point_count());
  for (size_t i = 0; i < p.centres.size(); ++i) {
    p.centres[i] = {state.points[3 * i], state.points[3 * i + 1], state.points[3 * i + 2]};
    if (!(p.radii[i] > 0.0) || !std::isfinite(p.radii[i]))
      throw std::runtime_error("particle " + std::to_string(i) + " has radius_m " +
                               std::to_string(p.radii[i]) + " (must be positive)");
  }
  return p;
}

std::pair<double, double> range_from_zero(const StateColouring& c, const std::vector<double>& v) {
  if (c.range) {
    if (!(c.range->second > c.range->first))
      throw std::runtime_error("colour range must have min < max");
    return *c.range;
  }
  double hi = 0.0;
  for (double x : v)
    if (std::isfinite(x)) hi = std::max(hi, x);
  return {0.0, hi > 0.0 ? hi : 1.0};
}

// "damage": particles by the number of cracks naming their id.
Scene damage_scene(const vtk::PolyData& state, const StateColouring& colouring) {
  StateParticles p = particles_of(state);
  if (p.centres.empty())
    throw std::runtime_error("nothing to draw: no particles (points with radius_m)");
  const std::vector<double> ids =
      scalar_values(point_array_sized(state, std::string(state_array::id.name)));
  const std::vector<double> cracks =
      field_values(state, state_array::crack_particle_ids, "the particles of broken bonds");
  std::unordered_map<int64_t, size_t> index;
  index.reserve(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) index[static_cast<int64_t>(ids[i])] = i;
  std::vector<double> count(ids.size(), 0.0);
  for (double id : cracks)
    if (auto it = index.find(static_cast<int64_t>(id)); it != index.end()) count[it->second] += 1;
  Scene scene;
  ColourBar bar;
  bar.title = "broken bonds";
  std::tie(bar.min, bar.max) = range_from_zero(colouring, count);
  Spheres spheres;
  spheres.centres = std::move(p.centres);
  spheres.radii = std::move(p.radii);
  spheres.colours = map_values(count, bar.map, bar.min, bar.max);
  scene.spheres.push_back(std::move(spheres));
  scene.colour_bar = bar;
  return scene;
}

// The joint surface of a model state, when it has one.
std::optional<TriangleMesh> joint_surface_of(const vtk::PolyData& state) {
  if (!state.find_field_array(std::string(state_array::joint_surface_triangles.name)))
    return std::nullopt;
  const std::vector<double> v = field_values(state, state_array::joint_surface_vertices, "");
  const std::vector<double> t = field_values(state, state_array::joint_surface_triangles, "");
  TriangleMesh mesh;
  mesh.vertices.resize(v.size() / 3);
  for (size_t k = 0; k < mesh.vertices.size(); ++k)
    mesh.vertices[k] = Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
  mesh.triangles.resize(t.size() / 3);
  for (size_t k = 0; k < mesh.triangles.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const double id = t[3 * k + c];
      if (!(id >= 0) || id >= static_cast<double>(mesh.vertices.size()))
        throw std::runtime_error("joint surface triangle " + std::to_string(k) +
                                 " names a missing vertex");
      mesh.triangles[k][c] = static_cast<uint32_t>(id);
    }
  return mesh;
}

Mesh to_mesh(const TriangleMesh& t) {
  Mesh m;
  m.points.reserve(t.vertices.size());
  for (const auto& v : t.vertices) m.points.push_back({v.x(), v.y(), v.z()});
  for (const auto& tri : t.triangles) m.add_polygon({tri[0], tri[1], tri[2]});
  return m;
}

std::vector<Crack> cracks_of(const vtk::PolyData& state) {
  const std::string why = "where the cracks are";
  const std::vector<double> pos = field_values(state, state_array::crack_position, why);
  const size_t n = pos.size() / 3;
  const std::vector<double> normal = field_values(state, state_array::crack_normal, n, why);
  const std::vector<double> size = field_values(state, state_array::crack_size, n, why);
  const std::vector<double> mode = field_values(state, state_array::crack_mode, n, why);
  // Older states have no crack_on_joint: none of their cracks is on the joint.
  std::vector<double> on_joint(n, 0.0);
  if (state.find_field_array(std::string(state_array::crack_on_joint.name)))
    on_joint = field_values(state, state_array::crack_on_joint, n, why);
  std::vector<Crack> cracks(n);
  for (size_t k = 0; k < n; ++k) {
    Crack& c = cracks[k];
    c.position = rj::Vec3(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]);
    c.normal = rj::Vec3(normal[3 * k], normal[3 * k + 1], normal[3 * k + 2]);
    c.size = size[k];
    c.mode = static_cast<CrackMode>(static_cast<uint8_t>(mode[k]));
    c.on_joint = on_joint[k] != 0.0;
  }
  return cracks;
}

// "cracks": a disc per crack, coloured by mode.
Scene cracks_scene(const vtk::PolyData& state) {
  const StateParticles p = particles_of(state);
  const std::vector<Crack> cracks = cracks_of(state);
  Scene scene;
  scene.frame = p.bounds();
  Discs discs;
  discs.segments = 16;
  discs.section_slab = 2.0; // cracks between the particles the plane cuts
  for (const Crack& c : cracks) {
    if (!c.position.allFinite() || !(c.size > 0.0) || !std::isfinite(c.size)) continue;
    const bool has_normal = c.normal.allFinite() && c.normal.norm() > 0.0;
    discs.centres.push_back({c.position.x(), c.position.y(), c.position.z()});
    discs.normals.push_back(has_normal ? Vec3{c.normal.x(), c.normal.y(), c.normal.z()}
                                       : Vec3{0, 0, 1});
    discs.radii.push_back(c.size);
    discs.colours.push_back(crack_mode_colour(static_cast<int>(c.mode)));
  }
  if (!discs.centres.empty()) scene.discs.push_back(std::move(discs));
  if (const auto surface = joint_surface_of(state)) {
    Mesh m = to_mesh(*surface);
    m.colours = {kPlain};
    m.opacity = 0.3;
    if (m.polygon_count() > 0) scene.meshes.push_back(std::move(m));
  }
  if (!scene.frame && !scene.has_geometry())
    throw std::runtime_error("nothing to draw: no particles and no cracks");
  scene.legend = {{"tension", crack_mode_colour(1)}, {"shear", crack_mode_colour(2)}};
  return scene;
}

// "joint-state": a short cylinder per smooth joint, coloured by state.
Scene joint_state_scene(const vtk::PolyData& state) {
  const StateParticles p = particles_of(state);
  if (p.centres.empty())
    throw std::runtime_error("nothing to draw: no particles (points with radius_m)");
  const std::string why = "the smooth joints";
  const std::vector<double> ends = field_values(state, state_array::smooth_joint_particles, why);
  const size_t n = ends.size() / 2;
  const std::vector<double> normal = field_values(state, state_array::smooth_joint_normal, n, why);
  const std::vector<double> st = field_values(state, state_array::smooth_joint_state, n, why);
  Scene scene;
  scene.frame = p.bounds();
  Discs discs;
  discs.segments = 16;
  discs.thickness = kJointDiscThickness;
  // The contacts of the particles the plane cuts: within a particle diameter of it.
  discs.section_slab = 2.0 / kJointDiscRadius;
  for (size_t k = 0; k < n; ++k) {
    const double a = ends[2 * k], b = ends[2 * k + 1];
    const double count = static_cast<double>(p.centres.size());
    if (!(a >= 0 && a < count && b >= 0 && b < count))
      throw std::runtime_error("smooth joint " + std::to_string(k) +
                               " joins particles that do not exist");
    const size_t i = static_cast<size_t>(a), j = static_cast<size_t>(b);
    const Vec3 &xi = p.centres[i], &xj = p.centres[j];
    const double ri = p.radii[i], rj = p.radii[j];
    Vec3 d{xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // The contact point: halfway across the gap (or overlap) between the two surfaces.
    const double at = len > 0.0 ? (ri + 0.5 * (len - ri - rj)) / len : 0.5;
    discs.centres.push_back({xi[0] + at * d[0], xi[1] + at * d[1], xi[2] + at * d[2]});
    Vec3 nrm{normal[3 * k], normal[3 * k + 1], normal[3 * k + 2]};
    if (!(std::abs(nrm[0]) + std::abs(nrm[1]) + std::abs(nrm[2]) > 0.0) ||
        !std::isfinite(nrm[0] + nrm[1] + nrm[2]))
      nrm = {0, 0, 1};
    discs.normals.push_back(nrm);
    discs.radii.push_back(kJointDiscRadius * std::min(ri, rj));
    discs.colours.push_back(joint_state_colour(static_cast<int>(st[k])));
  }
  if (!discs.centres.empty()) scene.discs.push_back(std::move(discs));
  for (int s : {3, 1, 2, 0})
    scene.legend.push_back({joint_state_name(static_cast<JointState>(s)), joint_state_colour(s)});
  return scene;
}

// "joint-damage": the joint surface by cracks per m2.
Scene joint_damage_scene(const vtk::PolyData& state, const StateColouring& colouring) {
  const StateParticles p = particles_of(state);
  const std::optional<TriangleMesh> surface = joint_surface_of(state);
  if (!surface || surface->triangle_count() == 0)
    throw std::runtime_error("no joint surface (field arrays joint_surface_vertices_m and "
                             "joint_surface_triangles)");
  const std::vector<Crack> cracks = cracks_of(state);
  const double band =
      colouring.damage_band_m > 0.0 ? colouring.damage_band_m : default_damage_band(p.radii);
  const std::vector<double> damage = damage_per_m2(*surface, crack_counts(*surface, cracks, band));
  Scene scene;
  scene.frame = p.bounds();
  ColourBar bar;
  bar.title = "cracks/m2";
  std::tie(bar.min, bar.max) = range_from_zero(colouring, damage);
  Mesh mesh = to_mesh(*surface);
  mesh.colours = map_values(damage, bar.map, bar.min, bar.max);
  scene.meshes.push_back(std::move(mesh));
  scene.colour_bar = bar;
  return scene;
}

// "lower-wall-damage", "upper-wall-damage": each wall's own surface by the cracks of its
// particles per m2, placed where their bonds were at insertion (joint/damage.hpp).
Scene wall_damage_scene(const vtk::PolyData& state, const StateColouring& colouring, bool upper) {
  const Model m = model_from_polydata(state, "the state");
  if (!m.joint || m.joint->mesh.triangle_count() == 0)
    throw std::runtime_error("no joint surface (field arrays joint_surface_vertices_m and "
                             "joint_surface_triangles)");
  const double band =
      colouring.damage_band_m > 0.0 ? colouring.damage_band_m : default_damage_band(m.particles.r);
  const WallCrackCounts counts = wall_crack_counts(m, band);
  const std::vector<double> damage =
      damage_per_m2(m.joint->mesh, upper ? counts.upper : counts.lower);
  Scene scene;
  scene.frame = particles_of(state).bounds();
  ColourBar bar;
  bar.title = upper ? "upper wall cracks/m2" : "lower wall cracks/m2";
  std::tie(bar.min, bar.max) = range_from_zero(colouring, damage);
  Mesh mesh = to_mesh(m.joint->mesh);
  mesh.colours = map_values(damage, bar.map, bar.min, bar.max);
  scene.meshes.push_back(std::move(mesh));
  scene.colour_bar = bar;
  return scene;
}

// "joint-contact": the joint surface's contact map (joint/contact_map.hpp), from the model the
// state holds.
Scene joint_contact_scene(const vtk::PolyData& state) {
  const Model m = model_from_polydata(state, "the state");
  if (!m.joint || m.joint->mesh.triangle_count() == 0)
    throw std::runtime_error("no joint surface (field arrays joint_surface_vertices_m and "
                             "joint_surface_triangles)");
  const ContactMap map = joint_contact_map(m);
  Scene scene;
  scene.frame = particles_of(state).bounds();
  Mesh mesh = to_mesh(m.joint->mesh);
  mesh.colours.clear();
  for (int8_t s : map.state) mesh.colours.push_back(joint_contact_colour(s));
  scene.meshes.push_back(std::move(mesh));
  scene.legend = {{"in contact", joint_contact_colour(1)},
                  {"not in contact", joint_contact_colour(0)},
                  {"not shared", joint_contact_colour(-1)}};
  return scene;
}

} // namespace

Rgb joint_contact_colour(int state) {
  return state > 0 ? categorical(0) : state == 0 ? Rgb{215, 215, 215} : Rgb{245, 245, 245};
}

bool is_model_colouring(const std::string& by) {
  return by == "displacement" || by == "damage" || by == "cracks" || by == "joint-state" ||
         by == "joint-damage" || by == "joint-contact" || by == "lower-wall-damage" ||
         by == "upper-wall-damage";
}

Rgb crack_mode_colour(int mode) {
  return mode == 1 ? categorical(3) : mode == 2 ? categorical(0) : Colormap::nan_colour();
}

Rgb joint_state_colour(int state) {
  switch (state) {
  case 0:
    return categorical(7); // open: grey
  case 1:
    return categorical(2); // sticking: green
  case 2:
    return categorical(1); // sliding: orange
  case 3:
    return categorical(4); // bonded: purple
  }
  return Colormap::nan_colour();
}

std::vector<double> scalar_values(const vtk::DataArray& array) {
  std::vector<double> all = as_doubles(array);
  const size_t c = static_cast<size_t>(array.components);
  if (c == 1) return all;
  std::vector<double> out(array.tuples());
  for (size_t i = 0; i < out.size(); ++i) {
    double s = 0.0;
    for (size_t k = 0; k < c; ++k) s += all[i * c + k] * all[i * c + k];
    out[i] = std::sqrt(s);
  }
  return out;
}

namespace {

Vec3 point_of(const vtk::PolyData& state, size_t i) {
  return {state.points[3 * i], state.points[3 * i + 1], state.points[3 * i + 2]};
}

// The particles as spheres (centres and radii; colours come later).
Spheres spheres_of(const vtk::PolyData& state) {
  const vtk::DataArray& radius_array = point_array_sized(state, radius_name);
  if (radius_array.components != 1)
    throw std::runtime_error("point array 'radius_m' must have one component");
  Spheres spheres;
  spheres.radii = as_doubles(radius_array);
  spheres.centres.resize(state.point_count());
  for (size_t i = 0; i < spheres.centres.size(); ++i) {
    spheres.centres[i] = point_of(state, i);
    if (!(spheres.radii[i] > 0.0) || !std::isfinite(spheres.radii[i]))
      throw std::runtime_error("particle " + std::to_string(i) + " has radius_m " +
                               std::to_string(spheres.radii[i]) + " (must be positive)");
  }
  return spheres;
}

// The polygons as one mesh over all the points.
Mesh mesh_of(const vtk::PolyData& state) {
  Mesh mesh;
  mesh.points.resize(state.point_count());
  for (size_t i = 0; i < mesh.points.size(); ++i) mesh.points[i] = point_of(state, i);
  mesh.connectivity = state.polys.connectivity;
  mesh.offsets = state.polys.offsets;
  return mesh;
}

// Polylines as their segments; segment k belongs to line cell line_cell[k].
Lines lines_of(const vtk::PolyData& state, std::vector<size_t>& line_cell) {
  Lines lines;
  lines.points.resize(state.point_count());
  for (size_t i = 0; i < lines.points.size(); ++i) lines.points[i] = point_of(state, i);
  int64_t begin = 0;
  for (size_t c = 0; c < state.lines.size(); ++c) {
    const int64_t end = state.lines.offsets[c];
    for (int64_t j = begin; j + 1 < end; ++j) {
      lines.segments.push_back({state.lines.connectivity[static_cast<size_t>(j)],
                                state.lines.connectivity[static_cast<size_t>(j + 1)]});
      line_cell.push_back(c);
    }
    begin = end;
  }
  lines.width_px = 2.0;
  return lines;
}

// What a state holds to be drawn, before it is coloured.
struct StateGeometry {
  bool has_particles = false, has_polygons = false;
  Spheres spheres;
  Mesh mesh;
  Lines lines;
  std::vector<size_t> line_cell;
};

// Colours every item by the values of the array `by` (point or cell data), with one range
// over everything drawn.
void colour_by_values(const vtk::PolyData& state, const StateColouring& colouring, StateGeometry& g,
                      Scene& scene) {
  const std::string& by = colouring.by;
  std::vector<double> particle_values, mesh_values, line_cell_values;
  if (g.has_particles) particle_values = scalar_values(point_array_sized(state, by));
  if (g.has_polygons)
    mesh_values = cell_values(state, state.polys, state.verts.size() + state.lines.size(), by);
  if (state.lines.size() > 0)
    line_cell_values = cell_values(state, state.lines, state.verts.size(), by);
  std::pair<double, double> range;
  if (colouring.range) {
    range = *colouring.range;
    if (!(range.second > range.first)) throw std::runtime_error("colour range must have min < max");
  } else {
    std::vector<double> all = particle_values;
    all.insert(all.end(), mesh_values.begin(), mesh_values.end());
    all.insert(all.end(), line_cell_values.begin(), line_cell_values.end());
    range = finite_range(all);
  }
  const vtk::DataArray* a = state.find_point_array(by);
  if (!a) a = state.find_cell_array(by);
  ColourBar bar;
  bar.title = a && a->components > 1 ? "|" + by + "|" : by;
  bar.min = range.first;
  bar.max = range.second;
  g.spheres.colours = map_values(particle_values, bar.map, bar.min, bar.max);
  g.mesh.colours = map_values(mesh_values, bar.map, bar.min, bar.max);
  for (size_t c : g.line_cell)
    g.lines.colours.push_back(bar.map.map(line_cell_values[c], bar.min, bar.max));
  scene.colour_bar = bar;
}

// Colours every item by the side of the joint it is on, with a legend of the sides present.
void colour_by_side(const vtk::PolyData& state, StateGeometry& g, Scene& scene) {
  const std::vector<double> side =
      scalar_values(point_array_sized(state, std::string(state_array::side.name)));
  bool below = false, above = false, neither = false;
  auto note = [&](double v) {
    (v < 0 ? below : v > 0 ? above : neither) = true;
    return side_colour(v);
  };
  if (g.has_particles) {
    g.spheres.colours.resize(side.size());
    for (size_t i = 0; i < side.size(); ++i) g.spheres.colours[i] = note(side[i]);
  }
  // Polygons and segments take their first point's side: sides are labelled per point
  // (check_cells saw to it that every polygon has one).
  if (g.has_polygons) {
    int64_t begin = 0;
    for (int64_t end : g.mesh.offsets) {
      g.mesh.colours.push_back(
          note(side[static_cast<size_t>(g.mesh.connectivity[static_cast<size_t>(begin)])]));
      begin = end;
    }
  }
  for (const auto& seg : g.lines.segments)
    g.lines.colours.push_back(note(side[static_cast<size_t>(seg[0])]));
  if (below) scene.legend.push_back({"below joint", categorical(0)});
  if (above) scene.legend.push_back({"above joint", categorical(1)});
  if (neither) scene.legend.push_back({"no side", Colormap::nan_colour()});
}

} // namespace

Scene state_scene(const vtk::PolyData& state, const StateColouring& colouring) {
  if (colouring.by == "displacement") {
    StateColouring c = colouring;
    c.by = std::string(state_array::displacement.name);
    return state_scene(state, c);
  }
  auto scaled = [](Scene scene) {
    scene.scale_bar = true;
    return scene;
  };
  if (colouring.by == "damage") return scaled(damage_scene(state, colouring));
  if (colouring.by == "cracks") return scaled(cracks_scene(state));
  if (colouring.by == "joint-state") return scaled(joint_state_scene(state));
  if (colouring.by == "joint-damage") return scaled(joint_damage_scene(state, colouring));
  if (colouring.by == "joint-contact") return scaled(joint_contact_scene(state));
  if (colouring.by == "lower-wall-damage")
    return scaled(wall_damage_scene(state, colouring, false));
  if (colouring.by == "upper-wall-damage") return scaled(wall_damage_scene(state, colouring, true));
  const size_t n = state.point_count();
  StateGeometry g;
  g.has_particles = n > 0 && state.find_point_array(radius_name) != nullptr;
  g.has_polygons = state.polys.size() > 0;
  const bool has_lines = state.lines.size() > 0;
  if (!g.has_particles && !g.has_polygons && !has_lines)
    throw std::runtime_error("nothing to draw: no particles (points with radius_m), lines or "
                             "polygons (the file has point arrays: " +
                             names(state.point_data) + ")");
  check_cells(state.polys, n, "polygon", 3, state.verts.size() + state.lines.size());
  // A line of fewer than 2 points has no segment: it is drawn as nothing, and its cell value
  // (NaN when empty) colours nothing.
  check_cells(state.lines, n, "line", 0, state.verts.size());
  if (g.has_particles) g.spheres = spheres_of(state);
  if (g.has_polygons) g.mesh = mesh_of(state);
  if (has_lines) g.lines = lines_of(state, g.line_cell);

  Scene scene;
  const std::string& by = colouring.by;
  if (by == "none") {
    g.spheres.colours = {kPlain};
    g.mesh.colours = {kPlain};
    g.lines.colours = {kPlain};
  } else if (by == state_array::side.name) {
    colour_by_side(state, g, scene);
  } else {
    colour_by_values(state, colouring, g, scene);
  }
  if (g.has_particles) scene.spheres.push_back(std::move(g.spheres));
  if (g.has_polygons) scene.meshes.push_back(std::move(g.mesh));
  if (!g.lines.segments.empty()) scene.lines.push_back(std::move(g.lines));
  scene.scale_bar = true;
  return scene;
}

} // namespace rj::render
