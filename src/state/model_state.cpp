#include "state/model_state.hpp"

#include <cmath>
#include <stdexcept>

#include "joint/joint_surface.hpp"
#include "solve/neighbors.hpp"

namespace rj {
namespace {

constexpr int64_t state_version = 1;

class Writer {
public:
  explicit Writer(vtk::PolyData& d) : d_(d) {}
  template <class T> void field(const std::string& name, std::vector<T> values, int comps = 1) {
    d_.field_data.push_back({name, comps, std::move(values)});
  }
  void field_vec3(const std::string& name, const std::vector<Vec3>& v) {
    field(name, flatten(v), 3);
  }
  void point_vec3(const std::string& name, const std::vector<Vec3>& v) {
    d_.point_data.push_back({name, 3, flatten(v)});
  }
  template <class T> void point(const std::string& name, std::vector<T> values) {
    d_.point_data.push_back({name, 1, std::move(values)});
  }
  static std::vector<double> flatten(const std::vector<Vec3>& v) {
    std::vector<double> out(3 * v.size());
    for (size_t k = 0; k < v.size(); ++k)
      for (int c = 0; c < 3; ++c) out[3 * k + c] = v[k][c];
    return out;
  }

private:
  vtk::PolyData& d_;
};

class Reader {
public:
  Reader(const vtk::PolyData& d, std::string what) : d_(d), what_(std::move(what)) {}

  template <class T>
  const std::vector<T>& field(const std::string& name, size_t tuples, int comps = 1) const {
    return check<T>(d_.field_array(name), tuples, comps);
  }
  std::vector<Vec3> field_vec3(const std::string& name, size_t tuples) const {
    return unflatten(field<double>(name, tuples, 3));
  }
  template <class T> const std::vector<T>& point(const std::string& name, int comps = 1) const {
    return check<T>(d_.point_array(name), d_.point_count(), comps);
  }
  std::vector<Vec3> point_vec3(const std::string& name) const {
    return unflatten(point<double>(name, 3));
  }
  size_t field_tuples(const std::string& name) const { return d_.field_array(name).tuples(); }
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(what_ + ": " + problem);
  }

private:
  template <class T>
  const std::vector<T>& check(const vtk::DataArray& a, size_t tuples, int comps) const {
    if (a.components != comps || a.tuples() != tuples)
      fail("array '" + a.name + "' has " + std::to_string(a.tuples()) + " tuples of " +
           std::to_string(a.components) + " components, expected " + std::to_string(tuples) +
           " of " + std::to_string(comps));
    return a.as<T>();
  }
  static std::vector<Vec3> unflatten(const std::vector<double>& f) {
    std::vector<Vec3> v(f.size() / 3);
    for (size_t k = 0; k < v.size(); ++k) v[k] = Vec3(f[3 * k], f[3 * k + 1], f[3 * k + 2]);
    return v;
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

std::vector<uint8_t> join_names(const std::vector<Wall>& walls) {
  std::vector<uint8_t> out;
  for (const Wall& w : walls) {
    out.insert(out.end(), w.name.begin(), w.name.end());
    out.push_back('\n');
  }
  return out;
}

} // namespace

vtk::PolyData model_to_polydata(const Model& m) {
  vtk::PolyData d;
  const Particles& p = m.particles;
  const size_t n = p.size();
  Writer w(d);
  d.points = Writer::flatten(p.x);
  d.verts.connectivity.resize(n);
  d.verts.offsets.resize(n);
  for (size_t k = 0; k < n; ++k) {
    d.verts.connectivity[k] = static_cast<int64_t>(k);
    d.verts.offsets[k] = static_cast<int64_t>(k + 1);
  }

  // Particles: what ParaView shows, and what the solver needs back.
  w.point("id", std::vector<int64_t>(p.id.begin(), p.id.end()));
  w.point("radius_m", p.r);
  w.point_vec3("velocity_m_per_s", p.v);
  w.point_vec3("angular_velocity_rad_per_s", p.w);
  std::vector<Vec3> disp(n);
  for (size_t k = 0; k < n; ++k) disp[k] = p.x[k] - p.x0[k];
  w.point_vec3("displacement_m", disp);
  w.point_vec3("force_N", p.f);
  w.point_vec3("moment_N_m", p.t);
  w.point("side", std::vector<int32_t>(p.side.begin(), p.side.end()));
  w.point("flags", p.flags);
  w.point("mass_kg", p.mass);
  w.point("inertia_kg_m2", p.inertia);
  w.point_vec3("initial_position_m", p.x0);
  w.point_vec3("build_position_m", p.x_ref);
  w.point("joint_distance_m", p.joint_distance);

  // Model-wide.
  w.field("rockjoint_state", std::vector<int64_t>{state_version});
  w.field("clock", std::vector<double>{m.time, m.dt, m.timestep_safety, m.critical_dt, m.skin});
  w.field("clock_steps", std::vector<int64_t>{m.step, m.last_build_step, m.auto_timestep ? 1 : 0,
                                              m.reorder ? 1 : 0});
  w.field("seed", std::vector<uint64_t>{m.seed});
  w.field("gravity_m_per_s2", std::vector<double>{m.gravity.x(), m.gravity.y(), m.gravity.z()}, 3);
  w.field("material", material_values(m.material));
  if (m.energy.on) {
    const EnergyLedger& e = m.energy;
    w.field("energy_J", std::vector<double>{e.started ? 1.0 : 0.0, e.boundary_work, e.friction,
                                            e.bond_breakage, e.damping, e.kinetic, e.strain,
                                            e.kinetic_start, e.strain_start});
  }

  // Walls.
  const size_t nw = m.walls.size();
  std::vector<Vec3> wp(nw), wn(nw), wv(nw), wu(nw), wf(nw);
  std::vector<double> half(2 * nw), area(nw), friction(nw), servo(4 * nw), stiff(nw);
  std::vector<uint8_t> finite(nw);
  std::vector<int64_t> contacts(nw);
  for (size_t k = 0; k < nw; ++k) {
    const Wall& x = m.walls[k];
    wp[k] = x.point, wn[k] = x.normal, wv[k] = x.velocity, wu[k] = x.axis_u, wf[k] = x.force;
    half[2 * k] = x.half_u, half[2 * k + 1] = x.half_v;
    area[k] = x.area, friction[k] = x.friction, stiff[k] = x.contact_stiffness;
    servo[4 * k] = x.servo.active ? 1.0 : 0.0, servo[4 * k + 1] = x.servo.target_stress;
    servo[4 * k + 2] = x.servo.relaxation, servo[4 * k + 3] = x.servo.max_speed;
    finite[k] = x.finite ? 1 : 0;
    contacts[k] = x.contacts;
  }
  w.field("wall_names", join_names(m.walls));
  w.field_vec3("wall_point_m", wp);
  w.field_vec3("wall_normal", wn);
  w.field_vec3("wall_velocity_m_per_s", wv);
  w.field_vec3("wall_axis_u", wu);
  w.field_vec3("wall_force_N", wf);
  w.field("wall_half_size_m", half, 2);
  w.field("wall_area_m2", area);
  w.field("wall_friction", friction);
  w.field("wall_servo", servo, 4);
  std::vector<double> servo_integral;
  for (const Wall& x : m.walls) {
    servo_integral.push_back(x.servo.integral_gain);
    servo_integral.push_back(x.servo.drift);
  }
  w.field("wall_servo_integral", servo_integral, 2);
  std::vector<double> servo_follow;
  for (const Wall& x : m.walls) servo_follow.push_back(x.servo.follow);
  w.field("wall_servo_follow", servo_follow);
  w.field("wall_finite", finite);
  std::vector<double> jaw, wall_stiffness;
  for (const Wall& x : m.walls) {
    jaw.push_back(x.jaw_radius);
    jaw.push_back(x.jaw_half_angle);
    wall_stiffness.push_back(x.stiffness_factor);
  }
  w.field("wall_jaw_radius_m_half_angle_rad", jaw, 2);
  w.field("wall_stiffness_factor", wall_stiffness);
  w.field("wall_contact_stiffness_N_per_m", stiff);
  w.field("wall_contacts", contacts);

  // Bonds.
  const size_t nb = m.bonds.size();
  std::vector<int64_t> ends(2 * nb);
  std::vector<double> fn(nb), mt(nb), st(nb), ss(nb);
  std::vector<Vec3> fs(nb), mb(nb);
  std::vector<uint8_t> state(nb);
  for (size_t k = 0; k < nb; ++k) {
    const ParallelBond& b = m.bonds[k];
    ends[2 * k] = b.i, ends[2 * k + 1] = b.j;
    fn[k] = b.normal_force, mt[k] = b.twist_moment, fs[k] = b.shear_force, mb[k] = b.bending_moment;
    st[k] = b.tensile_strength, ss[k] = b.shear_strength;
    state[k] = static_cast<uint8_t>(b.broken);
  }
  w.field("bond_particles", ends, 2);
  w.field("bond_normal_force_N", fn);
  w.field("bond_twist_moment_N_m", mt);
  w.field_vec3("bond_shear_force_N", fs);
  w.field_vec3("bond_bending_moment_N_m", mb);
  w.field("bond_tensile_strength_Pa", st);
  w.field("bond_shear_strength_Pa", ss);
  w.field("bond_broken_mode", state);

  // Smooth joints, and the joint surface they take their normals from.
  const size_t nj = m.smooth_joints.size();
  std::vector<int64_t> jends(2 * nj);
  std::vector<double> jfn(nj), jdil(nj), jst(nj), jss(nj), jov(nj), jgo(nj);
  std::vector<Vec3> jnormal(nj), jfs(nj);
  std::vector<uint8_t> jbonded(nj), jbroken(nj), jstate(nj);
  for (size_t k = 0; k < nj; ++k) {
    const SmoothJoint& sj = m.smooth_joints[k];
    jends[2 * k] = sj.i, jends[2 * k + 1] = sj.j;
    jnormal[k] = sj.normal, jfn[k] = sj.normal_force, jfs[k] = sj.shear_force;
    jdil[k] = sj.dilation, jst[k] = sj.tensile_strength, jss[k] = sj.shear_strength;
    jov[k] = sj.overlap, jgo[k] = sj.gouge_offset;
    jbonded[k] = sj.bonded ? 1 : 0;
    jbroken[k] = static_cast<uint8_t>(sj.broken);
    jstate[k] = static_cast<uint8_t>(sj.state);
  }
  w.field("smooth_joint_particles", jends, 2);
  w.field_vec3("smooth_joint_normal", jnormal);
  w.field("smooth_joint_normal_force_N", jfn);
  w.field_vec3("smooth_joint_shear_force_N", jfs);
  w.field("smooth_joint_dilation_m", jdil);
  w.field("smooth_joint_overlap_m", jov);
  w.field("smooth_joint_gouge_offset_m", jgo);
  w.field("smooth_joint_tensile_strength_Pa", jst);
  w.field("smooth_joint_shear_strength_Pa", jss);
  w.field("smooth_joint_bonded", jbonded);
  w.field("smooth_joint_broken_mode", jbroken);
  w.field("smooth_joint_state", jstate);
  if (m.joint) {
    const TriangleMesh& mesh = m.joint->mesh;
    std::vector<int64_t> tri(3 * mesh.triangle_count());
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
      for (int c = 0; c < 3; ++c) tri[3 * t + c] = mesh.triangles[t][c];
    w.field_vec3("joint_surface_vertices_m", mesh.vertices);
    w.field("joint_surface_triangles", tri, 3);
  }

  // Contact histories (only those carrying a shear force), and the neighbour-build record.
  const Interactions& in = m.interactions;
  auto put_histories = [&](const std::string& prefix, const std::vector<ContactHistory>& h) {
    std::vector<uint64_t> keys(h.size());
    std::vector<Vec3> f(h.size());
    for (size_t k = 0; k < h.size(); ++k) keys[k] = h[k].key, f[k] = h[k].shear_force;
    w.field(prefix + "_key", keys);
    w.field_vec3(prefix + "_shear_force_N", f);
  };
  put_histories("contact", in.built ? pair_histories(m) : std::vector<ContactHistory>{});
  put_histories("wall_contact", in.built ? wall_histories(m) : std::vector<ContactHistory>{});
  w.field("neighbors_built", std::vector<uint8_t>{static_cast<uint8_t>(in.built ? 1 : 0)});
  w.field("block_begin", std::vector<int64_t>(in.block_begin.begin(), in.block_begin.end()));
  w.field_vec3("wall_point_at_build_m", in.wall_point_at_build);

  // Cracks.
  const size_t nc = m.cracks.size();
  std::vector<Vec3> cp(nc), cn(nc);
  std::vector<double> ct(nc), cs(nc);
  std::vector<int64_t> cstep(nc), cid(2 * nc);
  std::vector<uint8_t> cmode(nc), conj(nc);
  for (size_t k = 0; k < nc; ++k) {
    const Crack& c = m.cracks[k];
    cp[k] = c.position, cn[k] = c.normal, ct[k] = c.time, cs[k] = c.size, cstep[k] = c.step;
    cid[2 * k] = c.id_i, cid[2 * k + 1] = c.id_j;
    cmode[k] = static_cast<uint8_t>(c.mode), conj[k] = c.on_joint ? 1 : 0;
  }
  w.field_vec3("crack_position_m", cp);
  w.field_vec3("crack_normal", cn);
  w.field("crack_time_s", ct);
  w.field("crack_size_m", cs);
  w.field("crack_step", cstep);
  w.field("crack_particle_ids", cid, 2);
  w.field("crack_mode", cmode);
  w.field("crack_on_joint", conj);

  // Applied loads.
  const size_t nl = m.loads.size();
  std::vector<int64_t> lp(nl);
  std::vector<Vec3> lf(nl), lm(nl);
  for (size_t k = 0; k < nl; ++k)
    lp[k] = m.loads[k].particle, lf[k] = m.loads[k].force, lm[k] = m.loads[k].moment;
  w.field("load_particle", lp);
  w.field_vec3("load_force_N", lf);
  w.field_vec3("load_moment_N_m", lm);
  return d;
}

Model model_from_polydata(const vtk::PolyData& d, const std::string& what) {
  Reader r(d, what);
  if (!d.find_field_array("rockjoint_state"))
    r.fail("not a rockjoint model state (no 'rockjoint_state' array; is it a surface or a frame?)");
  const int64_t version = r.field<int64_t>("rockjoint_state", 1)[0];
  if (version != state_version)
    r.fail("state format version " + std::to_string(version) + " is not supported (expected " +
           std::to_string(state_version) + ")");

  Model m;
  Particles& p = m.particles;
  const size_t n = d.point_count();
  p.x.resize(n);
  for (size_t k = 0; k < n; ++k)
    p.x[k] = Vec3(d.points[3 * k], d.points[3 * k + 1], d.points[3 * k + 2]);
  const auto& ids = r.point<int64_t>("id");
  p.id.assign(ids.begin(), ids.end());
  p.r = r.point<double>("radius_m");
  p.v = r.point_vec3("velocity_m_per_s");
  p.w = r.point_vec3("angular_velocity_rad_per_s");
  p.f = r.point_vec3("force_N");
  p.t = r.point_vec3("moment_N_m");
  const auto& side = r.point<int32_t>("side");
  p.side.assign(side.begin(), side.end());
  p.flags = r.point<uint8_t>("flags");
  p.mass = r.point<double>("mass_kg");
  p.inertia = r.point<double>("inertia_kg_m2");
  p.x0 = r.point_vec3("initial_position_m");
  p.x_ref = r.point_vec3("build_position_m");
  // States written before joints existed have no distances: no particle is on a joint.
  p.joint_distance = d.find_point_array("joint_distance_m") ? r.point<double>("joint_distance_m")
                                                            : std::vector<double>(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    if (!p.x[k].allFinite() || !std::isfinite(p.r[k]) || !(p.r[k] > 0.0) || !(p.mass[k] > 0.0) ||
        !(p.inertia[k] > 0.0))
      r.fail("particle " + std::to_string(p.id[k]) +
             " has a non-finite position or a radius, mass "
             "or inertia that is not positive");
  }

  const auto& clock = r.field<double>("clock", 5);
  m.time = clock[0], m.dt = clock[1], m.timestep_safety = clock[2], m.critical_dt = clock[3];
  m.skin = clock[4];
  const auto& steps = r.field<int64_t>("clock_steps", 4);
  m.step = steps[0], m.last_build_step = steps[1], m.auto_timestep = steps[2] != 0;
  m.reorder = steps[3] != 0;
  m.seed = r.field<uint64_t>("seed", 1)[0];
  const auto& g = r.field<double>("gravity_m_per_s2", 1, 3);
  m.gravity = Vec3(g[0], g[1], g[2]);
  // Older files carry the shear box's block frames (frame_velocity_m_per_s): damping frames
  // now come from the bond clusters, so those are ignored.
  m.material =
      material_from(r.field<double>("material", r.field_tuples("material") >= 20 ? 20 : 14));
  // The energy budget, when the run that wrote the file kept one.
  if (d.find_field_array("energy_J")) {
    const auto& e = r.field<double>("energy_J", 9);
    EnergyLedger& l = m.energy;
    l.on = true;
    l.started = e[0] != 0.0;
    l.boundary_work = e[1], l.friction = e[2], l.bond_breakage = e[3], l.damping = e[4];
    l.kinetic = e[5], l.strain = e[6], l.kinetic_start = e[7], l.strain_start = e[8];
  }

  const auto& names = d.field_array("wall_names").as<uint8_t>();
  std::vector<std::string> wall_names;
  std::string current;
  for (uint8_t c : names) {
    if (c == '\n') {
      wall_names.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(c));
    }
  }
  const size_t nw = wall_names.size();
  const auto wp = r.field_vec3("wall_point_m", nw), wn = r.field_vec3("wall_normal", nw),
             wv = r.field_vec3("wall_velocity_m_per_s", nw), wu = r.field_vec3("wall_axis_u", nw),
             wf = r.field_vec3("wall_force_N", nw);
  const auto& half = r.field<double>("wall_half_size_m", nw, 2);
  const auto& area = r.field<double>("wall_area_m2", nw);
  const auto& friction = r.field<double>("wall_friction", nw);
  const auto& servo = r.field<double>("wall_servo", nw, 4);
  const auto& finite = r.field<uint8_t>("wall_finite", nw);
  const auto& stiff = r.field<double>("wall_contact_stiffness_N_per_m", nw);
  const auto& contacts = r.field<int64_t>("wall_contacts", nw);
  for (size_t k = 0; k < nw; ++k) {
    Wall x;
    x.name = wall_names[k];
    x.point = wp[k], x.normal = wn[k], x.velocity = wv[k], x.axis_u = wu[k], x.force = wf[k];
    x.half_u = half[2 * k], x.half_v = half[2 * k + 1];
    x.area = area[k], x.friction = friction[k], x.contact_stiffness = stiff[k];
    x.servo.active = servo[4 * k] != 0.0, x.servo.target_stress = servo[4 * k + 1];
    x.servo.relaxation = servo[4 * k + 2], x.servo.max_speed = servo[4 * k + 3];
    x.finite = finite[k] != 0;
    if (d.find_field_array("wall_servo_integral")) {
      const auto& si = r.field<double>("wall_servo_integral", nw, 2);
      x.servo.integral_gain = si[2 * k], x.servo.drift = si[2 * k + 1];
    }
    if (d.find_field_array("wall_servo_follow"))
      x.servo.follow = r.field<double>("wall_servo_follow", nw)[k];
    if (d.find_field_array("wall_jaw_radius_m_half_angle_rad")) {
      const auto& jaw = r.field<double>("wall_jaw_radius_m_half_angle_rad", nw, 2);
      x.jaw_radius = jaw[2 * k], x.jaw_half_angle = jaw[2 * k + 1];
    }
    if (d.find_field_array("wall_stiffness_factor"))
      x.stiffness_factor = r.field<double>("wall_stiffness_factor", nw)[k];
    if (!(x.stiffness_factor > 0.0) || !(x.jaw_radius >= 0.0) || !(x.jaw_half_angle >= 0.0) ||
        !std::isfinite(x.stiffness_factor + x.jaw_radius + x.jaw_half_angle))
      r.fail("wall '" + x.name + "' has a bad jaw radius, arc or contact stiffness factor");
    x.contacts = static_cast<int>(contacts[k]);
    m.walls.push_back(x);
  }

  const size_t nb = r.field_tuples("bond_particles");
  const auto& ends = r.field<int64_t>("bond_particles", nb, 2);
  const auto& fn = r.field<double>("bond_normal_force_N", nb);
  const auto& mt = r.field<double>("bond_twist_moment_N_m", nb);
  const auto fs = r.field_vec3("bond_shear_force_N", nb);
  const auto mb = r.field_vec3("bond_bending_moment_N_m", nb);
  const auto& st = r.field<double>("bond_tensile_strength_Pa", nb);
  const auto& ss = r.field<double>("bond_shear_strength_Pa", nb);
  const auto& state = r.field<uint8_t>("bond_broken_mode", nb);
  m.bonds.resize(nb);
  for (size_t k = 0; k < nb; ++k) {
    ParallelBond& b = m.bonds[k];
    if (ends[2 * k] < 0 || ends[2 * k + 1] < 0 || static_cast<size_t>(ends[2 * k]) >= n ||
        static_cast<size_t>(ends[2 * k + 1]) >= n || ends[2 * k] == ends[2 * k + 1])
      r.fail("bond " + std::to_string(k) + " joins particles that do not exist");
    if (state[k] > 2) r.fail("bond " + std::to_string(k) + " has an unknown state");
    b.i = static_cast<uint32_t>(ends[2 * k]), b.j = static_cast<uint32_t>(ends[2 * k + 1]);
    b.normal_force = fn[k], b.twist_moment = mt[k], b.shear_force = fs[k];
    b.bending_moment = mb[k], b.tensile_strength = st[k], b.shear_strength = ss[k];
    b.broken = static_cast<CrackMode>(state[k]);
  }

  const size_t nj =
      d.find_field_array("smooth_joint_particles") ? r.field_tuples("smooth_joint_particles") : 0;
  if (nj > 0) {
    const auto& jends = r.field<int64_t>("smooth_joint_particles", nj, 2);
    const auto jnormal = r.field_vec3("smooth_joint_normal", nj);
    const auto& jfn = r.field<double>("smooth_joint_normal_force_N", nj);
    const auto jfs = r.field_vec3("smooth_joint_shear_force_N", nj);
    const auto& jdil = r.field<double>("smooth_joint_dilation_m", nj);
    const auto& jst = r.field<double>("smooth_joint_tensile_strength_Pa", nj);
    const auto& jss = r.field<double>("smooth_joint_shear_strength_Pa", nj);
    const auto& jbonded = r.field<uint8_t>("smooth_joint_bonded", nj);
    const auto& jbroken = r.field<uint8_t>("smooth_joint_broken_mode", nj);
    const auto& jstate = r.field<uint8_t>("smooth_joint_state", nj);
    // Older files have no overlaps: the next step measures them, except a gouge grain's.
    const std::vector<double>* jov = d.find_field_array("smooth_joint_overlap_m")
                                         ? &r.field<double>("smooth_joint_overlap_m", nj)
                                         : nullptr;
    const std::vector<double>* jgo = d.find_field_array("smooth_joint_gouge_offset_m")
                                         ? &r.field<double>("smooth_joint_gouge_offset_m", nj)
                                         : nullptr;
    m.smooth_joints.resize(nj);
    for (size_t k = 0; k < nj; ++k) {
      SmoothJoint& sj = m.smooth_joints[k];
      if (jends[2 * k] < 0 || jends[2 * k + 1] < 0 || static_cast<size_t>(jends[2 * k]) >= n ||
          static_cast<size_t>(jends[2 * k + 1]) >= n || jends[2 * k] == jends[2 * k + 1])
        r.fail("smooth joint " + std::to_string(k) + " joins particles that do not exist");
      if (jbroken[k] > 2 || jstate[k] > 3)
        r.fail("smooth joint " + std::to_string(k) + " has an unknown state");
      if (!jnormal[k].allFinite() || std::abs(jnormal[k].norm() - 1.0) > 1e-6)
        r.fail("smooth joint " + std::to_string(k) + " has no unit normal");
      sj.i = static_cast<uint32_t>(jends[2 * k]), sj.j = static_cast<uint32_t>(jends[2 * k + 1]);
      sj.normal = jnormal[k], sj.normal_force = jfn[k], sj.shear_force = jfs[k];
      sj.dilation = jdil[k], sj.tensile_strength = jst[k], sj.shear_strength = jss[k];
      if (jov) sj.overlap = (*jov)[k];
      if (jgo) sj.gouge_offset = (*jgo)[k];
      sj.bonded = jbonded[k] != 0;
      sj.broken = static_cast<CrackMode>(jbroken[k]);
      sj.state = static_cast<JointState>(jstate[k]);
    }
  }
  if (d.find_field_array("joint_surface_triangles")) {
    const size_t nt = r.field_tuples("joint_surface_triangles");
    const size_t nv = r.field_tuples("joint_surface_vertices_m");
    const auto& tri = r.field<int64_t>("joint_surface_triangles", nt, 3);
    TriangleMesh mesh;
    mesh.vertices = r.field_vec3("joint_surface_vertices_m", nv);
    mesh.triangles.resize(nt);
    for (size_t t = 0; t < nt; ++t)
      for (int c = 0; c < 3; ++c) {
        if (tri[3 * t + c] < 0 || static_cast<size_t>(tri[3 * t + c]) >= nv)
          r.fail("joint surface triangle " + std::to_string(t) + " names a missing vertex");
        mesh.triangles[t][c] = static_cast<uint32_t>(tri[3 * t + c]);
      }
    try {
      m.joint = std::make_shared<const JointSurface>(std::move(mesh));
    } catch (const std::exception& e) {
      r.fail(std::string("joint surface: ") + e.what());
    }
  }

  auto get_histories = [&](const std::string& prefix) {
    const size_t nh = r.field_tuples(prefix + "_key");
    const auto& keys = r.field<uint64_t>(prefix + "_key", nh);
    const auto f = r.field_vec3(prefix + "_shear_force_N", nh);
    std::vector<ContactHistory> h(nh);
    for (size_t k = 0; k < nh; ++k) h[k] = {keys[k], f[k]};
    return h;
  };
  const auto pair_hist = get_histories("contact");
  const auto wall_hist = get_histories("wall_contact");
  const bool built = r.field<uint8_t>("neighbors_built", 1)[0] != 0;
  const auto& blocks = d.field_array("block_begin").as<int64_t>();
  m.interactions.block_begin.assign(blocks.begin(), blocks.end());
  m.interactions.wall_point_at_build =
      r.field_vec3("wall_point_at_build_m", r.field_tuples("wall_point_at_build_m"));

  const size_t nc = r.field_tuples("crack_time_s");
  const auto cp = r.field_vec3("crack_position_m", nc), cn = r.field_vec3("crack_normal", nc);
  const auto& ct = r.field<double>("crack_time_s", nc);
  const auto& cs = r.field<double>("crack_size_m", nc);
  const auto& cstep = r.field<int64_t>("crack_step", nc);
  const auto& cid = r.field<int64_t>("crack_particle_ids", nc, 2);
  const auto& cmode = r.field<uint8_t>("crack_mode", nc);
  const auto& conj = r.field<uint8_t>("crack_on_joint", nc);
  m.cracks.resize(nc);
  for (size_t k = 0; k < nc; ++k) {
    Crack& c = m.cracks[k];
    c.position = cp[k], c.normal = cn[k], c.time = ct[k], c.size = cs[k], c.step = cstep[k];
    c.id_i = static_cast<uint32_t>(cid[2 * k]), c.id_j = static_cast<uint32_t>(cid[2 * k + 1]);
    c.mode = static_cast<CrackMode>(cmode[k]), c.on_joint = conj[k] != 0;
  }

  const size_t nl = r.field_tuples("load_particle");
  const auto& lp = r.field<int64_t>("load_particle", nl);
  const auto lf = r.field_vec3("load_force_N", nl), lm = r.field_vec3("load_moment_N_m", nl);
  for (size_t k = 0; k < nl; ++k) {
    if (lp[k] < 0 || static_cast<size_t>(lp[k]) >= n) r.fail("a load acts on a missing particle");
    m.loads.push_back({static_cast<uint32_t>(lp[k]), lf[k], lm[k]});
  }

  if (built) {
    try {
      restore_neighbors(m, pair_hist, wall_hist);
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
