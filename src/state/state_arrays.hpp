#pragma once
// The arrays of a model state file, said once. Each entry gives an array's name, where it
// lives (point data: one tuple per particle; field data: model-wide, any length), its element
// type and its number of components. The writer (model_to_polydata), the reader
// (model_from_polydata) and the renderer (render/state_scene) all name arrays through these
// entries, and docs/state-format.md is checked against `every` by a test, so a name, a type
// or a width cannot drift between them.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

namespace rj::state_array {

enum class Holder : uint8_t { point, field };

// Whether a reader must find the array. Optional arrays are absent from files written before
// they existed, or written only when the model has the thing (a joint, an energy budget); the
// reader then takes the model's default. An optional array with a `required_with` is part of
// a group: needed whenever that array is there.
enum class Presence : uint8_t { required, optional };

template <class T, int Components> struct Array {
  using value_type = T;
  static constexpr int components = Components;
  std::string_view name;
  Holder holder;
  Presence presence;
  std::string_view meaning; // for the format table: units and the order of components
  std::string_view required_with = {};
};

// VTK XML's name for an element type (the type= attribute of a DataArray).
template <class T> constexpr std::string_view vtk_type_name() {
  if constexpr (std::is_same_v<T, double>)
    return "Float64";
  else if constexpr (std::is_same_v<T, int64_t>)
    return "Int64";
  else if constexpr (std::is_same_v<T, int32_t>)
    return "Int32";
  else if constexpr (std::is_same_v<T, uint64_t>)
    return "UInt64";
  else if constexpr (std::is_same_v<T, uint8_t>)
    return "UInt8";
  else
    static_assert(sizeof(T) == 0, "no state array has this element type");
}

constexpr Holder point = Holder::point, field = Holder::field;
constexpr Presence required = Presence::required, optional = Presence::optional;

// Particles (point data), in the model's particle order.
inline constexpr Array<int64_t, 1> id{"id", point, required,
                                      "particle id, kept through reordering"};
inline constexpr Array<double, 1> radius{"radius_m", point, required, "radius, m"};
inline constexpr Array<double, 3> velocity{"velocity_m_per_s", point, required, "m/s"};
inline constexpr Array<double, 3> angular_velocity{"angular_velocity_rad_per_s", point, required,
                                                   "rad/s"};
inline constexpr Array<double, 3> displacement{
    "displacement_m", point, optional,
    "position minus initial position, m (for ParaView; not read back)"};
inline constexpr Array<double, 3> force{"force_N", point, required, "resultant force, N"};
inline constexpr Array<double, 3> moment{"moment_N_m", point, required, "resultant moment, N·m"};
inline constexpr Array<int32_t, 1> side{"side", point, required,
                                        "-1 below the joint, +1 above, 0 neither"};
inline constexpr Array<uint8_t, 1> flags{"flags", point, required,
                                         "bits: 1 motion prescribed, 2 gouge grain"};
inline constexpr Array<double, 1> mass{"mass_kg", point, required, "kg"};
inline constexpr Array<double, 1> inertia{"inertia_kg_m2", point, required,
                                          "moment of inertia, kg·m²"};
inline constexpr Array<double, 3> initial_position{
    "initial_position_m", point, required,
    "position when the model was made or the joint inserted, m"};
inline constexpr Array<double, 3> build_position{"build_position_m", point, required,
                                                 "position at the last neighbour build, m"};
inline constexpr Array<double, 1> joint_distance{
    "joint_distance_m", point, optional,
    "distance of the centre from the joint surface at insertion, m (≥ 0)"};

// Model-wide (field data).
inline constexpr Array<int64_t, 1> format_version{"rockjoint_state", field, required,
                                                  "format version (1); marks a model state"};
inline constexpr Array<double, 1> clock{
    "clock", field, required,
    "5 values: time s, time step s, safety factor, critical step s, skin m"};
inline constexpr Array<int64_t, 1> clock_steps{
    "clock_steps", field, required,
    "4 values: step, step of the last neighbour build, automatic time step, reordering (0/1)"};
inline constexpr Array<uint64_t, 1> seed{"seed", field, required, "random seed of the model"};
inline constexpr Array<double, 3> gravity{"gravity_m_per_s2", field, required, "m/s²"};
inline constexpr Array<double, 1> material{
    "material", field, required,
    "20 values (14 in files without smooth-joint properties), in the order given under the table"};
inline constexpr Array<double, 1> energy{
    "energy_J", field, optional,
    "9 values when the run keeps an energy budget: started (0/1), boundary work, friction, "
    "bond breakage, damping, kinetic, strain, kinetic at start, strain at start; J"};

// Walls: one tuple per wall, in wall order.
inline constexpr Array<uint8_t, 1> wall_names{"wall_names", field, required,
                                              "the names, each ended by a newline"};
inline constexpr Array<double, 3> wall_point{"wall_point_m", field, required,
                                             "a point of the plane (a rectangle's centre), m"};
inline constexpr Array<double, 3> wall_normal{"wall_normal", field, required,
                                              "unit normal, towards the particles"};
inline constexpr Array<double, 3> wall_velocity{"wall_velocity_m_per_s", field, required, "m/s"};
inline constexpr Array<double, 3> wall_axis_u{"wall_axis_u", field, required,
                                              "first in-plane axis of a finite wall"};
inline constexpr Array<double, 3> wall_force{"wall_force_N", field, required,
                                             "force of the particles on the wall, N"};
inline constexpr Array<double, 2> wall_half_size{"wall_half_size_m", field, required,
                                                 "half extents along u and v, m"};
inline constexpr Array<double, 1> wall_area{"wall_area_m2", field, required,
                                            "area the servo divides by, m²"};
inline constexpr Array<double, 1> wall_friction{"wall_friction", field, required,
                                                "friction coefficient"};
inline constexpr Array<double, 4> wall_servo{
    "wall_servo", field, required, "active (0/1), target stress Pa, relaxation, maximum speed m/s"};
inline constexpr Array<double, 2> wall_servo_integral{"wall_servo_integral", field, optional,
                                                      "integral gain 1/s, drift m/s"};
inline constexpr Array<double, 1> wall_servo_follow{
    "wall_servo_follow", field, optional, "share of its particles' velocity the wall follows"};
inline constexpr Array<uint8_t, 1> wall_finite{"wall_finite", field, required,
                                               "1 rectangle, 0 infinite plane"};
inline constexpr Array<double, 2> wall_jaw{"wall_jaw_radius_m_half_angle_rad", field, optional,
                                           "curved jaw: radius m, half arc rad (0: flat)"};
inline constexpr Array<double, 1> wall_stiffness_factor{
    "wall_stiffness_factor", field, optional, "wall contact stiffness over the particles'"};
inline constexpr Array<double, 1> wall_contact_stiffness{"wall_contact_stiffness_N_per_m", field,
                                                         required, "N/m"};
inline constexpr Array<int64_t, 1> wall_contacts{"wall_contacts", field, required,
                                                 "particles touching the wall at the last step"};

// Parallel bonds: one tuple per bond, in bond order.
inline constexpr Array<int64_t, 2> bond_particles{"bond_particles", field, required,
                                                  "particle indices i, j"};
inline constexpr Array<double, 1> bond_normal_force{"bond_normal_force_N", field, required,
                                                    "N, tension positive"};
inline constexpr Array<double, 1> bond_twist_moment{"bond_twist_moment_N_m", field, required,
                                                    "N·m"};
inline constexpr Array<double, 3> bond_shear_force{"bond_shear_force_N", field, required, "N"};
inline constexpr Array<double, 3> bond_bending_moment{"bond_bending_moment_N_m", field, required,
                                                      "N·m"};
inline constexpr Array<double, 1> bond_tensile_strength{"bond_tensile_strength_Pa", field, required,
                                                        "Pa"};
inline constexpr Array<double, 1> bond_shear_strength{"bond_shear_strength_Pa", field, required,
                                                      "Pa"};
inline constexpr Array<uint8_t, 1> bond_broken_mode{"bond_broken_mode", field, required,
                                                    "0 intact, 1 tension, 2 shear"};

// Smooth joints: one tuple per smooth joint. A file with none may lack them all.
inline constexpr Array<int64_t, 2> smooth_joint_particles{"smooth_joint_particles", field, optional,
                                                          "particle indices i, j"};
inline constexpr Array<double, 3> smooth_joint_normal{"smooth_joint_normal", field, optional,
                                                      "unit normal of the joint plane",
                                                      "smooth_joint_particles"};
inline constexpr Array<double, 1> smooth_joint_normal_force{"smooth_joint_normal_force_N", field,
                                                            optional, "N, compression positive",
                                                            "smooth_joint_particles"};
inline constexpr Array<double, 3> smooth_joint_shear_force{"smooth_joint_shear_force_N", field,
                                                           optional, "N", "smooth_joint_particles"};
inline constexpr Array<double, 1> smooth_joint_dilation{"smooth_joint_dilation_m", field, optional,
                                                        "accumulated dilation, m",
                                                        "smooth_joint_particles"};
inline constexpr Array<double, 1> smooth_joint_overlap{
    "smooth_joint_overlap_m", field, optional,
    "normal overlap of the two walls at the last update, m"};
inline constexpr Array<double, 1> smooth_joint_gouge_offset{
    "smooth_joint_gouge_offset_m", field, optional,
    "a gouge grain's joint acts on the overlap beyond this depth, m (negative: no gouge grain "
    "yet)"};
inline constexpr Array<double, 1> smooth_joint_tensile_strength{
    "smooth_joint_tensile_strength_Pa", field, optional, "Pa (bonded joints)",
    "smooth_joint_particles"};
inline constexpr Array<double, 1> smooth_joint_shear_strength{"smooth_joint_shear_strength_Pa",
                                                              field, optional, "Pa (bonded joints)",
                                                              "smooth_joint_particles"};
inline constexpr Array<uint8_t, 1> smooth_joint_bonded{"smooth_joint_bonded", field, optional,
                                                       "0/1", "smooth_joint_particles"};
inline constexpr Array<uint8_t, 1> smooth_joint_broken_mode{
    "smooth_joint_broken_mode", field, optional, "0 intact, 1 tension, 2 shear",
    "smooth_joint_particles"};
inline constexpr Array<uint8_t, 1> smooth_joint_state{"smooth_joint_state", field, optional,
                                                      "0 open, 1 sticking, 2 sliding, 3 bonded",
                                                      "smooth_joint_particles"};

// The joint surface the smooth joints take their normals from (written when there is one).
inline constexpr Array<double, 3> joint_surface_vertices{"joint_surface_vertices_m", field,
                                                         optional, "m", "joint_surface_triangles"};
inline constexpr Array<int64_t, 3> joint_surface_triangles{"joint_surface_triangles", field,
                                                           optional, "vertex indices"};

// Contact histories (those carrying a shear force) and the neighbour-build record.
inline constexpr Array<uint64_t, 1> contact_key{"contact_key", field, required,
                                                "smaller id × 2³² + larger id"};
inline constexpr Array<double, 3> contact_shear_force{"contact_shear_force_N", field, required,
                                                      "N"};
inline constexpr Array<uint64_t, 1> wall_contact_key{"wall_contact_key", field, required,
                                                     "particle id × 2³² + wall index"};
inline constexpr Array<double, 3> wall_contact_shear_force{"wall_contact_shear_force_N", field,
                                                           required, "N"};
inline constexpr Array<uint8_t, 1> neighbors_built{
    "neighbors_built", field, required,
    "1: the neighbour lists were live when saved (rebuilt from the histories)"};
inline constexpr Array<int64_t, 1> block_begin{"block_begin", field, required,
                                               "first particle of each block"};
inline constexpr Array<double, 3> wall_point_at_build{"wall_point_at_build_m", field, required,
                                                      "each wall's point at the last build, m"};

// Cracks: one tuple per broken bond or smooth joint, in the order they broke.
inline constexpr Array<double, 3> crack_position{"crack_position_m", field, required, "m"};
inline constexpr Array<double, 3> crack_normal{"crack_normal", field, required, "unit normal"};
inline constexpr Array<double, 1> crack_time{"crack_time_s", field, required, "s"};
inline constexpr Array<double, 1> crack_size{"crack_size_m", field, required, "disc radius, m"};
inline constexpr Array<int64_t, 1> crack_step{"crack_step", field, required, "step"};
inline constexpr Array<int64_t, 2> crack_particle_ids{"crack_particle_ids", field, required,
                                                      "ids of the two particles"};
inline constexpr Array<uint8_t, 1> crack_mode{"crack_mode", field, required, "1 tension, 2 shear"};
inline constexpr Array<uint8_t, 1> crack_on_joint{"crack_on_joint", field, required,
                                                  "1: a bonded smooth joint broke"};

// Loads applied to single particles.
inline constexpr Array<int64_t, 1> load_particle{"load_particle", field, required,
                                                 "particle index"};
inline constexpr Array<double, 3> load_force{"load_force_N", field, required, "N"};
inline constexpr Array<double, 3> load_moment{"load_moment_N_m", field, required, "N·m"};

// Every array, in the order the writer puts them.
inline constexpr auto every = std::tie(
    id, radius, velocity, angular_velocity, displacement, force, moment, side, flags, mass, inertia,
    initial_position, build_position, joint_distance, format_version, clock, clock_steps, seed,
    gravity, material, energy, wall_names, wall_point, wall_normal, wall_velocity, wall_axis_u,
    wall_force, wall_half_size, wall_area, wall_friction, wall_servo, wall_servo_integral,
    wall_servo_follow, wall_finite, wall_jaw, wall_stiffness_factor, wall_contact_stiffness,
    wall_contacts, bond_particles, bond_normal_force, bond_twist_moment, bond_shear_force,
    bond_bending_moment, bond_tensile_strength, bond_shear_strength, bond_broken_mode,
    smooth_joint_particles, smooth_joint_normal, smooth_joint_normal_force,
    smooth_joint_shear_force, smooth_joint_dilation, smooth_joint_overlap,
    smooth_joint_gouge_offset, smooth_joint_tensile_strength, smooth_joint_shear_strength,
    smooth_joint_bonded, smooth_joint_broken_mode, smooth_joint_state, joint_surface_vertices,
    joint_surface_triangles, contact_key, contact_shear_force, wall_contact_key,
    wall_contact_shear_force, neighbors_built, block_begin, wall_point_at_build, crack_position,
    crack_normal, crack_time, crack_size, crack_step, crack_particle_ids, crack_mode,
    crack_on_joint, load_particle, load_force, load_moment);

// One row of the format table, for listings and checks.
struct Row {
  std::string_view name;
  Holder holder;
  std::string_view type; // VTK XML type name
  int components;
  Presence presence;
  std::string_view meaning;
  std::string_view required_with;
};

inline std::vector<Row> table() {
  return std::apply(
      [](const auto&... a) {
        return std::vector<Row>{
            Row{a.name, a.holder, vtk_type_name<typename std::decay_t<decltype(a)>::value_type>(),
                std::decay_t<decltype(a)>::components, a.presence, a.meaning, a.required_with}...};
      },
      every);
}

} // namespace rj::state_array
