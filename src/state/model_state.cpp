#include "state/model_state.hpp"

#include <cmath>
#include <stdexcept>

#include "joint/joint_surface.hpp"
#include "solve/neighbors.hpp"
#include "state/state_arrays.hpp"

namespace rj {
namespace {

namespace A = state_array;

constexpr int64_t state_version = 1;

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (size_t k = 0; k < v.size(); ++k)
    for (int c = 0; c < 3; ++c) out[3 * k + c] = v[k][c];
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& f) {
  std::vector<Vec3> v(f.size() / 3);
  for (size_t k = 0; k < v.size(); ++k) v[k] = Vec3(f[3 * k], f[3 * k + 1], f[3 * k + 2]);
  return v;
}

// Puts arrays where their table entry says, with its name and width.
class Writer {
public:
  explicit Writer(vtk::PolyData& d) : d_(d) {}
  template <class T, int C> void put(const A::Array<T, C>& a, std::vector<T> values) {
    auto& holder = a.holder == A::Holder::point ? d_.point_data : d_.field_data;
    holder.push_back({std::string(a.name), C, std::move(values)});
  }
  void put_vectors(const A::Array<double, 3>& a, const std::vector<Vec3>& v) { put(a, flatten(v)); }

private:
  vtk::PolyData& d_;
};

// Takes arrays by their table entry, checking type, width and length.
class Reader {
public:
  Reader(const vtk::PolyData& d, std::string what) : d_(d), what_(std::move(what)) {}

  template <class T, int C> bool has(const A::Array<T, C>& a) const { return find(a) != nullptr; }
  // The tuples of an array whose length sets its group's (bonds, cracks, ...); its width is
  // checked first, so that a wrong one is reported against this array, not the next.
  template <class T, int C> size_t tuples(const A::Array<T, C>& a) const {
    const vtk::DataArray& v = array(a);
    if (v.components != C)
      fail("array '" + v.name + "' has " + std::to_string(v.components) +
           " components, expected " + std::to_string(C));
    return v.tuples();
  }
  // A point array has one tuple per particle; a field array the given count.
  template <class T, int C> const std::vector<T>& get(const A::Array<T, C>& a) const {
    return get(a, d_.point_count());
  }
  template <class T, int C> const std::vector<T>& get(const A::Array<T, C>& a, size_t n) const {
    const vtk::DataArray& v = array(a);
    if (v.components != C || v.tuples() != n)
      fail("array '" + v.name + "' has " + std::to_string(v.tuples()) + " tuples of " +
           std::to_string(v.components) + " components, expected " + std::to_string(n) + " of " +
           std::to_string(C));
    return v.as<T>();
  }
  // The whole of a field array whose length is its own (block starts, wall names).
  template <class T, int C> const std::vector<T>& all(const A::Array<T, C>& a) const {
    return get(a, tuples(a));
  }
  std::vector<Vec3> vectors(const A::Array<double, 3>& a) const { return unflatten(get(a)); }
  std::vector<Vec3> vectors(const A::Array<double, 3>& a, size_t n) const {
    return unflatten(get(a, n));
  }
  // An optional array, or nullptr when the file has none.
  template <class T, int C>
  const std::vector<T>* optional(const A::Array<T, C>& a, size_t n) const {
    return has(a) ? &get(a, n) : nullptr;
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(what_ + ": " + problem);
  }

private:
  template <class T, int C> const vtk::DataArray* find(const A::Array<T, C>& a) const {
    const std::string name(a.name);
    return a.holder == A::Holder::point ? d_.find_point_array(name) : d_.find_field_array(name);
  }
  template <class T, int C> const vtk::DataArray& array(const A::Array<T, C>& a) const {
    if (const vtk::DataArray* v = find(a)) return *v;
    fail(std::string("missing ") + (a.holder == A::Holder::point ? "point" : "field") + " array '" +
         std::string(a.name) + "'");
  }
  const vtk::PolyData& d_;
  std::string what_;
};

std::vector<double> material_values(const Material& m) {
  return {m.density,
          m.contact.modulus,
          m.contact.stiffness_ratio,
          m.contact.friction,
          m.bond.radius_multiplier,
          m.bond.modulus,
          m.bond.stiffness_ratio,
          m.bond.tensile_mean,
          m.bond.tensile_std,
          m.bond.shear_mean,
          m.bond.shear_std,
          m.bond.coulomb ? 1.0 : 0.0,
          m.bond.friction_angle,
          m.damping,
          m.smooth_joint.normal_stiffness,
          m.smooth_joint.shear_stiffness,
          m.smooth_joint.friction,
          m.smooth_joint.dilation_angle,
          m.smooth_joint.tensile_strength,
          m.smooth_joint.shear_strength};
}

Material material_from(const std::vector<double>& v) {
  Material m;
  m.density = v[0];
  m.contact.modulus = v[1];
  m.contact.stiffness_ratio = v[2];
  m.contact.friction = v[3];
  m.bond.radius_multiplier = v[4];
  m.bond.modulus = v[5];
  m.bond.stiffness_ratio = v[6];
  m.bond.tensile_mean = v[7];
  m.bond.tensile_std = v[8];
  m.bond.shear_mean = v[9];
  m.bond.shear_std = v[10];
  m.bond.coulomb = v[11] != 0.0;
  m.bond.friction_angle = v[12];
  m.damping = v[13];
  // States written before the smooth-joint properties existed hold 14 values.
  if (v.size() >= 20) {
    m.smooth_joint.normal_stiffness = v[14];
    m.smooth_joint.shear_stiffness = v[15];
    m.smooth_joint.friction = v[16];
    m.smooth_joint.dilation_angle = v[17];
    m.smooth_joint.tensile_strength = v[18];
    m.smooth_joint.shear_strength = v[19];
  }
  return m;
}

// Particle indices i, j of a pair as stored; a pair naming a missing particle, or the same
// one twice, fails the read.
std::pair<uint32_t, uint32_t> pair_at(const Reader& r, const std::vector<int64_t>& ends, size_t k,
                                      size_t particles, const char* what) {
  const int64_t i = ends[2 * k], j = ends[2 * k + 1];
  if (i < 0 || j < 0 || static_cast<size_t>(i) >= particles ||
      static_cast<size_t>(j) >= particles || i == j)
    r.fail(std::string(what) + " " + std::to_string(k) + " joins particles that do not exist");
  return {static_cast<uint32_t>(i), static_cast<uint32_t>(j)};
}

// --- writing, part by part -------------------------------------------------------------------

void put_particles(Writer& w, const Particles& p) {
  const size_t n = p.size();
  w.put(A::id, std::vector<int64_t>(p.id.begin(), p.id.end()));
  w.put(A::radius, p.r);
  w.put_vectors(A::velocity, p.v);
  w.put_vectors(A::angular_velocity, p.w);
  std::vector<Vec3> disp(n);
  for (size_t k = 0; k < n; ++k) disp[k] = p.x[k] - p.x0[k];
  w.put_vectors(A::displacement, disp);
  w.put_vectors(A::force, p.f);
  w.put_vectors(A::moment, p.t);
  w.put(A::side, std::vector<int32_t>(p.side.begin(), p.side.end()));
  w.put(A::flags, p.flags);
  w.put(A::mass, p.mass);
  w.put(A::inertia, p.inertia);
  w.put_vectors(A::initial_position, p.x0);
  w.put_vectors(A::build_position, p.x_ref);
  w.put(A::joint_distance, p.joint_distance);
}

void put_model_wide(Writer& w, const Model& m) {
  w.put(A::format_version, {state_version});
  w.put(A::clock, {m.time, m.dt, m.timestep_safety, m.critical_dt, m.skin});
  w.put(A::clock_steps, {m.step, m.last_build_step, m.auto_timestep ? 1 : 0, m.reorder ? 1 : 0});
  w.put(A::seed, {m.seed});
  w.put_vectors(A::gravity, {m.gravity});
  w.put(A::material, material_values(m.material));
  if (m.energy.on) {
    const EnergyLedger& e = m.energy;
    w.put(A::energy, {e.started ? 1.0 : 0.0, e.boundary_work, e.friction, e.bond_breakage,
                      e.damping, e.kinetic, e.strain, e.kinetic_start, e.strain_start});
  }
}

void put_walls(Writer& w, const std::vector<Wall>& walls) {
  std::vector<uint8_t> names, finite;
  std::vector<Vec3> point, normal, velocity, axis_u, force;
  std::vector<double> half, area, friction, servo, servo_integral, follow, jaw, factor, stiffness;
  std::vector<int64_t> contacts;
  for (const Wall& x : walls) {
    names.insert(names.end(), x.name.begin(), x.name.end());
    names.push_back('\n');
    point.push_back(x.point), normal.push_back(x.normal), velocity.push_back(x.velocity);
    axis_u.push_back(x.axis_u), force.push_back(x.force);
    half.insert(half.end(), {x.half_u, x.half_v});
    area.push_back(x.area), friction.push_back(x.friction);
    servo.insert(servo.end(), {x.servo.active ? 1.0 : 0.0, x.servo.target_stress,
                               x.servo.relaxation, x.servo.max_speed});
    servo_integral.insert(servo_integral.end(), {x.servo.integral_gain, x.servo.drift});
    follow.push_back(x.servo.follow);
    finite.push_back(x.finite ? 1 : 0);
    jaw.insert(jaw.end(), {x.jaw_radius, x.jaw_half_angle});
    factor.push_back(x.stiffness_factor), stiffness.push_back(x.contact_stiffness);
    contacts.push_back(x.contacts);
  }
  w.put(A::wall_names, names);
  w.put_vectors(A::wall_point, point);
  w.put_vectors(A::wall_normal, normal);
  w.put_vectors(A::wall_velocity, velocity);
  w.put_vectors(A::wall_axis_u, axis_u);
  w.put_vectors(A::wall_force, force);
  w.put(A::wall_half_size, half);
  w.put(A::wall_area, area);
  w.put(A::wall_friction, friction);
  w.put(A::wall_servo, servo);
  w.put(A::wall_servo_integral, servo_integral);
  w.put(A::wall_servo_follow, follow);
  w.put(A::wall_finite, finite);
  w.put(A::wall_jaw, jaw);
  w.put(A::wall_stiffness_factor, factor);
  w.put(A::wall_contact_stiffness, stiffness);
  w.put(A::wall_contacts, contacts);
}

void put_bonds(Writer& w, const std::vector<ParallelBond>& bonds) {
  std::vector<int64_t> ends;
  std::vector<double> fn, mt, st, ss;
  std::vector<Vec3> fs, mb;
  std::vector<uint8_t> mode;
  for (const ParallelBond& b : bonds) {
    ends.insert(ends.end(), {b.i, b.j});
    fn.push_back(b.normal_force), mt.push_back(b.twist_moment);
    fs.push_back(b.shear_force), mb.push_back(b.bending_moment);
    st.push_back(b.tensile_strength), ss.push_back(b.shear_strength);
    mode.push_back(static_cast<uint8_t>(b.broken));
  }
  w.put(A::bond_particles, ends);
  w.put(A::bond_normal_force, fn);
  w.put(A::bond_twist_moment, mt);
  w.put_vectors(A::bond_shear_force, fs);
  w.put_vectors(A::bond_bending_moment, mb);
  w.put(A::bond_tensile_strength, st);
  w.put(A::bond_shear_strength, ss);
  w.put(A::bond_broken_mode, mode);
}

void put_smooth_joints(Writer& w, const std::vector<SmoothJoint>& joints) {
  std::vector<int64_t> ends;
  std::vector<double> fn, dil, ov, go, st, ss;
  std::vector<Vec3> normal, fs;
  std::vector<uint8_t> bonded, broken, state;
  for (const SmoothJoint& sj : joints) {
    ends.insert(ends.end(), {sj.i, sj.j});
    normal.push_back(sj.normal), fn.push_back(sj.normal_force), fs.push_back(sj.shear_force);
    dil.push_back(sj.dilation), ov.push_back(sj.overlap), go.push_back(sj.gouge_offset);
    st.push_back(sj.tensile_strength), ss.push_back(sj.shear_strength);
    bonded.push_back(sj.bonded ? 1 : 0);
    broken.push_back(static_cast<uint8_t>(sj.broken));
    state.push_back(static_cast<uint8_t>(sj.state));
  }
  w.put(A::smooth_joint_particles, ends);
  w.put_vectors(A::smooth_joint_normal, normal);
  w.put(A::smooth_joint_normal_force, fn);
  w.put_vectors(A::smooth_joint_shear_force, fs);
  w.put(A::smooth_joint_dilation, dil);
  w.put(A::smooth_joint_overlap, ov);
  w.put(A::smooth_joint_gouge_offset, go);
  w.put(A::smooth_joint_tensile_strength, st);
  w.put(A::smooth_joint_shear_strength, ss);
  w.put(A::smooth_joint_bonded, bonded);
  w.put(A::smooth_joint_broken_mode, broken);
  w.put(A::smooth_joint_state, state);
}

void put_joint_surface(Writer& w, const TriangleMesh& mesh) {
  std::vector<int64_t> tri;
  for (const auto& t : mesh.triangles) tri.insert(tri.end(), t.begin(), t.end());
  w.put_vectors(A::joint_surface_vertices, mesh.vertices);
  w.put(A::joint_surface_triangles, tri);
}

// Contact histories (only those carrying a shear force), and the neighbour-build record.
void put_interactions(Writer& w, const Model& m) {
  const Interactions& in = m.interactions;
  auto put_histories = [&](const A::Array<uint64_t, 1>& key, const A::Array<double, 3>& force,
                           const std::vector<ContactHistory>& h) {
    std::vector<uint64_t> keys;
    std::vector<Vec3> f;
    for (const ContactHistory& c : h) keys.push_back(c.key), f.push_back(c.shear_force);
    w.put(key, keys);
    w.put_vectors(force, f);
  };
  const std::vector<ContactHistory> none;
  put_histories(A::contact_key, A::contact_shear_force, in.built ? pair_histories(m) : none);
  put_histories(A::wall_contact_key, A::wall_contact_shear_force,
                in.built ? wall_histories(m) : none);
  w.put(A::neighbors_built, {static_cast<uint8_t>(in.built ? 1 : 0)});
  w.put(A::block_begin, std::vector<int64_t>(in.block_begin.begin(), in.block_begin.end()));
  w.put_vectors(A::wall_point_at_build, in.wall_point_at_build);
}

void put_cracks(Writer& w, const std::vector<Crack>& cracks) {
  std::vector<Vec3> position, normal;
  std::vector<double> time, size;
  std::vector<int64_t> step, ids;
  std::vector<uint8_t> mode, on_joint;
  for (const Crack& c : cracks) {
    position.push_back(c.position), normal.push_back(c.normal);
    time.push_back(c.time), size.push_back(c.size), step.push_back(c.step);
    ids.insert(ids.end(), {c.id_i, c.id_j});
    mode.push_back(static_cast<uint8_t>(c.mode)), on_joint.push_back(c.on_joint ? 1 : 0);
  }
  w.put_vectors(A::crack_position, position);
  w.put_vectors(A::crack_normal, normal);
  w.put(A::crack_time, time);
  w.put(A::crack_size, size);
  w.put(A::crack_step, step);
  w.put(A::crack_particle_ids, ids);
  w.put(A::crack_mode, mode);
  w.put(A::crack_on_joint, on_joint);
}

void put_loads(Writer& w, const std::vector<AppliedLoad>& loads) {
  std::vector<int64_t> particle;
  std::vector<Vec3> force, moment;
  for (const AppliedLoad& l : loads)
    particle.push_back(l.particle), force.push_back(l.force), moment.push_back(l.moment);
  w.put(A::load_particle, particle);
  w.put_vectors(A::load_force, force);
  w.put_vectors(A::load_moment, moment);
}

// --- reading, part by part -------------------------------------------------------------------

void check_version(const Reader& r) {
  if (!r.has(A::format_version))
    r.fail("not a rockjoint model state (no '" + std::string(A::format_version.name) +
           "' array; is it a surface or a frame?)");
  const int64_t version = r.get(A::format_version, 1)[0];
  if (version != state_version)
    r.fail("state format version " + std::to_string(version) + " is not supported (expected " +
           std::to_string(state_version) + ")");
}

Particles read_particles(const Reader& r, const vtk::PolyData& d) {
  Particles p;
  const size_t n = d.point_count();
  p.x.resize(n);
  for (size_t k = 0; k < n; ++k)
    p.x[k] = Vec3(d.points[3 * k], d.points[3 * k + 1], d.points[3 * k + 2]);
  const auto& ids = r.get(A::id);
  p.id.assign(ids.begin(), ids.end());
  p.r = r.get(A::radius);
  p.v = r.vectors(A::velocity);
  p.w = r.vectors(A::angular_velocity);
  p.f = r.vectors(A::force);
  p.t = r.vectors(A::moment);
  const auto& side = r.get(A::side);
  p.side.assign(side.begin(), side.end());
  p.flags = r.get(A::flags);
  p.mass = r.get(A::mass);
  p.inertia = r.get(A::inertia);
  p.x0 = r.vectors(A::initial_position);
  p.x_ref = r.vectors(A::build_position);
  // States written before joints existed have no distances: no particle is on a joint.
  p.joint_distance = r.has(A::joint_distance) ? r.get(A::joint_distance) : std::vector(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    if (!p.x[k].allFinite() || !std::isfinite(p.r[k]) || !(p.r[k] > 0.0) || !(p.mass[k] > 0.0) ||
        !(p.inertia[k] > 0.0))
      r.fail("particle " + std::to_string(p.id[k]) +
             " has a non-finite position or a radius, mass "
             "or inertia that is not positive");
  }
  return p;
}

void read_model_wide(const Reader& r, Model& m) {
  const auto& clock = r.get(A::clock, 5);
  m.time = clock[0], m.dt = clock[1], m.timestep_safety = clock[2], m.critical_dt = clock[3];
  m.skin = clock[4];
  const auto& steps = r.get(A::clock_steps, 4);
  m.step = steps[0], m.last_build_step = steps[1], m.auto_timestep = steps[2] != 0;
  m.reorder = steps[3] != 0;
  m.seed = r.get(A::seed, 1)[0];
  m.gravity = r.vectors(A::gravity, 1)[0];
  // Older files carry the shear box's block frames (frame_velocity_m_per_s): damping frames
  // now come from the bond clusters, so those are ignored.
  m.material = material_from(r.get(A::material, r.tuples(A::material) >= 20 ? 20 : 14));
  // The energy budget, when the run that wrote the file kept one.
  if (const auto* e = r.optional(A::energy, 9)) {
    EnergyLedger& l = m.energy;
    l.on = true;
    l.started = (*e)[0] != 0.0;
    l.boundary_work = (*e)[1], l.friction = (*e)[2], l.bond_breakage = (*e)[3];
    l.damping = (*e)[4], l.kinetic = (*e)[5], l.strain = (*e)[6];
    l.kinetic_start = (*e)[7], l.strain_start = (*e)[8];
  }
}

std::vector<Wall> read_walls(const Reader& r) {
  std::vector<std::string> names(1);
  for (uint8_t c : r.all(A::wall_names)) {
    if (c == '\n')
      names.emplace_back();
    else
      names.back().push_back(static_cast<char>(c));
  }
  names.pop_back(); // what follows the last newline is no wall
  const size_t nw = names.size();
  const auto point = r.vectors(A::wall_point, nw), normal = r.vectors(A::wall_normal, nw),
             velocity = r.vectors(A::wall_velocity, nw), axis_u = r.vectors(A::wall_axis_u, nw),
             force = r.vectors(A::wall_force, nw);
  const auto& half = r.get(A::wall_half_size, nw);
  const auto& area = r.get(A::wall_area, nw);
  const auto& friction = r.get(A::wall_friction, nw);
  const auto& servo = r.get(A::wall_servo, nw);
  const auto& finite = r.get(A::wall_finite, nw);
  const auto& stiffness = r.get(A::wall_contact_stiffness, nw);
  const auto& contacts = r.get(A::wall_contacts, nw);
  const auto* integral = r.optional(A::wall_servo_integral, nw);
  const auto* follow = r.optional(A::wall_servo_follow, nw);
  const auto* jaw = r.optional(A::wall_jaw, nw);
  const auto* factor = r.optional(A::wall_stiffness_factor, nw);
  std::vector<Wall> walls(nw);
  for (size_t k = 0; k < nw; ++k) {
    Wall& x = walls[k];
    x.name = names[k];
    x.point = point[k], x.normal = normal[k], x.velocity = velocity[k], x.axis_u = axis_u[k];
    x.force = force[k];
    x.half_u = half[2 * k], x.half_v = half[2 * k + 1];
    x.area = area[k], x.friction = friction[k], x.contact_stiffness = stiffness[k];
    x.servo.active = servo[4 * k] != 0.0, x.servo.target_stress = servo[4 * k + 1];
    x.servo.relaxation = servo[4 * k + 2], x.servo.max_speed = servo[4 * k + 3];
    x.finite = finite[k] != 0;
    if (integral)
      x.servo.integral_gain = (*integral)[2 * k], x.servo.drift = (*integral)[2 * k + 1];
    if (follow) x.servo.follow = (*follow)[k];
    if (jaw) x.jaw_radius = (*jaw)[2 * k], x.jaw_half_angle = (*jaw)[2 * k + 1];
    if (factor) x.stiffness_factor = (*factor)[k];
    if (!(x.stiffness_factor > 0.0) || !(x.jaw_radius >= 0.0) || !(x.jaw_half_angle >= 0.0) ||
        !std::isfinite(x.stiffness_factor + x.jaw_radius + x.jaw_half_angle))
      r.fail("wall '" + x.name + "' has a bad jaw radius, arc or contact stiffness factor");
    x.contacts = static_cast<int>(contacts[k]);
  }
  return walls;
}

std::vector<ParallelBond> read_bonds(const Reader& r, size_t particles) {
  const size_t nb = r.tuples(A::bond_particles);
  const auto& ends = r.get(A::bond_particles, nb);
  const auto& fn = r.get(A::bond_normal_force, nb);
  const auto& mt = r.get(A::bond_twist_moment, nb);
  const auto fs = r.vectors(A::bond_shear_force, nb);
  const auto mb = r.vectors(A::bond_bending_moment, nb);
  const auto& st = r.get(A::bond_tensile_strength, nb);
  const auto& ss = r.get(A::bond_shear_strength, nb);
  const auto& mode = r.get(A::bond_broken_mode, nb);
  std::vector<ParallelBond> bonds(nb);
  for (size_t k = 0; k < nb; ++k) {
    ParallelBond& b = bonds[k];
    std::tie(b.i, b.j) = pair_at(r, ends, k, particles, "bond");
    if (mode[k] > 2) r.fail("bond " + std::to_string(k) + " has an unknown state");
    b.normal_force = fn[k], b.twist_moment = mt[k], b.shear_force = fs[k];
    b.bending_moment = mb[k], b.tensile_strength = st[k], b.shear_strength = ss[k];
    b.broken = static_cast<CrackMode>(mode[k]);
  }
  return bonds;
}

std::vector<SmoothJoint> read_smooth_joints(const Reader& r, size_t particles) {
  const size_t nj = r.has(A::smooth_joint_particles) ? r.tuples(A::smooth_joint_particles) : 0;
  if (nj == 0) return {};
  const auto& ends = r.get(A::smooth_joint_particles, nj);
  const auto normal = r.vectors(A::smooth_joint_normal, nj);
  const auto& fn = r.get(A::smooth_joint_normal_force, nj);
  const auto fs = r.vectors(A::smooth_joint_shear_force, nj);
  const auto& dil = r.get(A::smooth_joint_dilation, nj);
  const auto& st = r.get(A::smooth_joint_tensile_strength, nj);
  const auto& ss = r.get(A::smooth_joint_shear_strength, nj);
  const auto& bonded = r.get(A::smooth_joint_bonded, nj);
  const auto& broken = r.get(A::smooth_joint_broken_mode, nj);
  const auto& state = r.get(A::smooth_joint_state, nj);
  // Older files have no overlaps: the next step measures them, except a gouge grain's.
  const auto* overlap = r.optional(A::smooth_joint_overlap, nj);
  const auto* gouge_offset = r.optional(A::smooth_joint_gouge_offset, nj);
  std::vector<SmoothJoint> joints(nj);
  for (size_t k = 0; k < nj; ++k) {
    SmoothJoint& sj = joints[k];
    std::tie(sj.i, sj.j) = pair_at(r, ends, k, particles, "smooth joint");
    if (broken[k] > 2 || state[k] > 3)
      r.fail("smooth joint " + std::to_string(k) + " has an unknown state");
    if (!normal[k].allFinite() || std::abs(normal[k].norm() - 1.0) > 1e-6)
      r.fail("smooth joint " + std::to_string(k) + " has no unit normal");
    sj.normal = normal[k], sj.normal_force = fn[k], sj.shear_force = fs[k];
    sj.dilation = dil[k], sj.tensile_strength = st[k], sj.shear_strength = ss[k];
    if (overlap) sj.overlap = (*overlap)[k];
    if (gouge_offset) sj.gouge_offset = (*gouge_offset)[k];
    sj.bonded = bonded[k] != 0;
    sj.broken = static_cast<CrackMode>(broken[k]);
    sj.state = static_cast<JointState>(state[k]);
  }
  return joints;
}

std::shared_ptr<const JointSurface> read_joint_surface(const Reader& r) {
  if (!r.has(A::joint_surface_triangles)) return nullptr;
  const size_t nt = r.tuples(A::joint_surface_triangles);
  const auto& tri = r.get(A::joint_surface_triangles, nt);
  TriangleMesh mesh;
  mesh.vertices = r.vectors(A::joint_surface_vertices, r.tuples(A::joint_surface_vertices));
  const size_t nv = mesh.vertices.size();
  mesh.triangles.resize(nt);
  for (size_t t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) {
      if (tri[3 * t + c] < 0 || static_cast<size_t>(tri[3 * t + c]) >= nv)
        r.fail("joint surface triangle " + std::to_string(t) + " names a missing vertex");
      mesh.triangles[t][c] = static_cast<uint32_t>(tri[3 * t + c]);
    }
  try {
    return std::make_shared<const JointSurface>(std::move(mesh));
  } catch (const std::exception& e) {
    r.fail(std::string("joint surface: ") + e.what());
  }
}

std::vector<ContactHistory> read_histories(const Reader& r, const A::Array<uint64_t, 1>& key,
                                           const A::Array<double, 3>& force) {
  const size_t nh = r.tuples(key);
  const auto& keys = r.get(key, nh);
  const auto f = r.vectors(force, nh);
  std::vector<ContactHistory> h(nh);
  for (size_t k = 0; k < nh; ++k) h[k] = {keys[k], f[k]};
  return h;
}

std::vector<Crack> read_cracks(const Reader& r) {
  const size_t nc = r.tuples(A::crack_time);
  const auto position = r.vectors(A::crack_position, nc), normal = r.vectors(A::crack_normal, nc);
  const auto& time = r.get(A::crack_time, nc);
  const auto& size = r.get(A::crack_size, nc);
  const auto& step = r.get(A::crack_step, nc);
  const auto& ids = r.get(A::crack_particle_ids, nc);
  const auto& mode = r.get(A::crack_mode, nc);
  const auto& on_joint = r.get(A::crack_on_joint, nc);
  std::vector<Crack> cracks(nc);
  for (size_t k = 0; k < nc; ++k) {
    Crack& c = cracks[k];
    c.position = position[k], c.normal = normal[k], c.time = time[k], c.size = size[k];
    c.step = step[k];
    c.id_i = static_cast<uint32_t>(ids[2 * k]), c.id_j = static_cast<uint32_t>(ids[2 * k + 1]);
    c.mode = static_cast<CrackMode>(mode[k]), c.on_joint = on_joint[k] != 0;
  }
  return cracks;
}

std::vector<AppliedLoad> read_loads(const Reader& r, size_t particles) {
  const size_t nl = r.tuples(A::load_particle);
  const auto& particle = r.get(A::load_particle, nl);
  const auto force = r.vectors(A::load_force, nl), moment = r.vectors(A::load_moment, nl);
  std::vector<AppliedLoad> loads;
  for (size_t k = 0; k < nl; ++k) {
    if (particle[k] < 0 || static_cast<size_t>(particle[k]) >= particles)
      r.fail("a load acts on a missing particle");
    loads.push_back({static_cast<uint32_t>(particle[k]), force[k], moment[k]});
  }
  return loads;
}

} // namespace

vtk::PolyData model_to_polydata(const Model& m) {
  vtk::PolyData d;
  const size_t n = m.particles.size();
  d.points = flatten(m.particles.x);
  d.verts.connectivity.resize(n);
  d.verts.offsets.resize(n);
  for (size_t k = 0; k < n; ++k) {
    d.verts.connectivity[k] = static_cast<int64_t>(k);
    d.verts.offsets[k] = static_cast<int64_t>(k + 1);
  }
  Writer w(d);
  put_particles(w, m.particles);
  put_model_wide(w, m);
  put_walls(w, m.walls);
  put_bonds(w, m.bonds);
  put_smooth_joints(w, m.smooth_joints);
  if (m.joint) put_joint_surface(w, m.joint->mesh);
  put_interactions(w, m);
  put_cracks(w, m.cracks);
  put_loads(w, m.loads);
  return d;
}

Model model_from_polydata(const vtk::PolyData& d, const std::string& what) {
  const Reader r(d, what);
  check_version(r);
  Model m;
  m.particles = read_particles(r, d);
  const size_t n = m.particles.size();
  read_model_wide(r, m);
  m.walls = read_walls(r);
  m.bonds = read_bonds(r, n);
  m.smooth_joints = read_smooth_joints(r, n);
  m.joint = read_joint_surface(r);
  const auto pair_history = read_histories(r, A::contact_key, A::contact_shear_force);
  const auto wall_history = read_histories(r, A::wall_contact_key, A::wall_contact_shear_force);
  const bool built = r.get(A::neighbors_built, 1)[0] != 0;
  const auto& blocks = r.all(A::block_begin);
  m.interactions.block_begin.assign(blocks.begin(), blocks.end());
  m.interactions.wall_point_at_build =
      r.vectors(A::wall_point_at_build, r.tuples(A::wall_point_at_build));
  m.cracks = read_cracks(r);
  m.loads = read_loads(r, n);
  if (built) {
    try {
      restore_neighbors(m, pair_history, wall_history);
    } catch (const std::exception& e) {
      r.fail(e.what());
    }
  }
  return m;
}

void save_model(const std::filesystem::path& path, const Model& m) {
  vtk::write_vtp(path, model_to_polydata(m));
}

Model load_model(const std::filesystem::path& path) {
  return model_from_polydata(vtk::read_vtp(path), path.string());
}

} // namespace rj
