#include "state/paraview_export.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "joint/contact_map.hpp"
#include "joint/damage.hpp"
#include "joint/joint_surface.hpp"
#include "state/state_arrays.hpp"
#include "surface/locator.hpp"

namespace rj::paraview {

namespace fs = std::filesystem;

namespace {

void put(std::vector<double>& out, const Vec3& v) {
  out.insert(out.end(), {v.x(), v.y(), v.z()});
}

// Points for the particles that pairs refer to (each once, in index order), so that a pair
// part holds only the particles it needs; new_index maps a particle index to its point.
struct PairPoints {
  std::vector<int64_t> new_index;
};

PairPoints pair_points(vtk::PolyData& d, const Particles& p,
                       const std::vector<std::pair<uint32_t, uint32_t>>& pairs) {
  PairPoints pp;
  pp.new_index.assign(p.size(), -1);
  for (const auto& [i, j] : pairs) pp.new_index[i] = pp.new_index[j] = 0;
  std::vector<int64_t> ids;
  std::vector<double> radii;
  int64_t next = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    if (pp.new_index[k] < 0) continue;
    pp.new_index[k] = next++;
    put(d.points, p.x[k]);
    ids.push_back(p.id[k]);
    radii.push_back(p.r[k]);
  }
  for (const auto& [i, j] : pairs) {
    d.lines.connectivity.push_back(pp.new_index[i]);
    d.lines.connectivity.push_back(pp.new_index[j]);
    d.lines.offsets.push_back(static_cast<int64_t>(d.lines.connectivity.size()));
  }
  // The same names as the state's particles, so one ParaView filter serves both.
  d.point_data.push_back({std::string(state_array::id.name), 1, ids});
  d.point_data.push_back({std::string(state_array::radius.name), 1, radii});
  return pp;
}

void check_pairs(const Particles& p, const std::vector<std::pair<uint32_t, uint32_t>>& pairs,
                 const char* what) {
  for (size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k].first >= p.size() || pairs[k].second >= p.size())
      throw std::invalid_argument(std::string(what) + " " + std::to_string(k) +
                                  " joins a particle that does not exist");
}

// Unit vectors u, v across the unit normal n.
void basis(const Vec3& n, Vec3& u, Vec3& v) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  u = n.cross(a).normalized();
  v = n.cross(u);
}

// Particle extent, for the size of infinite walls.
std::array<double, 6> particle_bounds(const Particles& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> b{inf, -inf, inf, -inf, inf, -inf};
  for (size_t k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      b[2 * a] = std::min(b[2 * a], p.x[k][a] - p.r[k]);
      b[2 * a + 1] = std::max(b[2 * a + 1], p.x[k][a] + p.r[k]);
    }
  return b;
}

} // namespace

vtk::PolyData bonds_polydata(const Model& m) {
  vtk::PolyData d;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(m.bonds.size());
  for (const ParallelBond& b : m.bonds) pairs.emplace_back(b.i, b.j);
  check_pairs(m.particles, pairs, "bond");
  pair_points(d, m.particles, pairs);
  const size_t n = m.bonds.size();
  std::vector<double> fn(n), mt(n), st(n), ss(n), fs, mb;
  std::vector<uint8_t> mode(n);
  fs.reserve(3 * n);
  mb.reserve(3 * n);
  for (size_t k = 0; k < n; ++k) {
    const ParallelBond& b = m.bonds[k];
    fn[k] = b.normal_force, mt[k] = b.twist_moment;
    st[k] = b.tensile_strength, ss[k] = b.shear_strength;
    put(fs, b.shear_force);
    put(mb, b.bending_moment);
    mode[k] = static_cast<uint8_t>(b.broken);
  }
  d.cell_data.push_back({"normal_force_N", 1, fn});
  d.cell_data.push_back({"shear_force_N", 3, fs});
  d.cell_data.push_back({"twist_moment_N_m", 1, mt});
  d.cell_data.push_back({"bending_moment_N_m", 3, mb});
  d.cell_data.push_back({"tensile_strength_Pa", 1, st});
  d.cell_data.push_back({"shear_strength_Pa", 1, ss});
  d.cell_data.push_back({"broken_mode", 1, mode});
  return d;
}

vtk::PolyData joints_polydata(const Model& m) {
  vtk::PolyData d;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(m.smooth_joints.size());
  for (const SmoothJoint& j : m.smooth_joints) pairs.emplace_back(j.i, j.j);
  check_pairs(m.particles, pairs, "smooth joint");
  pair_points(d, m.particles, pairs);
  const size_t n = m.smooth_joints.size();
  std::vector<double> normal, fn(n), fs, dil(n), st(n), ss(n);
  std::vector<uint8_t> state(n), bonded(n), broken(n);
  normal.reserve(3 * n);
  fs.reserve(3 * n);
  for (size_t k = 0; k < n; ++k) {
    const SmoothJoint& j = m.smooth_joints[k];
    state[k] = static_cast<uint8_t>(j.state);
    put(normal, j.normal);
    fn[k] = j.normal_force;
    put(fs, j.shear_force);
    dil[k] = j.dilation;
    bonded[k] = j.bonded ? 1 : 0;
    broken[k] = static_cast<uint8_t>(j.broken);
    st[k] = j.tensile_strength, ss[k] = j.shear_strength;
  }
  d.cell_data.push_back({"state", 1, state});
  d.cell_data.push_back({"normal", 3, normal});
  d.cell_data.push_back({"normal_force_N", 1, fn});
  d.cell_data.push_back({"shear_force_N", 3, fs});
  d.cell_data.push_back({"dilation_m", 1, dil});
  d.cell_data.push_back({"bonded", 1, bonded});
  d.cell_data.push_back({"broken_mode", 1, broken});
  d.cell_data.push_back({"tensile_strength_Pa", 1, st});
  d.cell_data.push_back({"shear_strength_Pa", 1, ss});
  return d;
}

vtk::PolyData cracks_polydata(const Model& m) {
  vtk::PolyData d;
  const size_t n = m.cracks.size();
  std::vector<double> size(n), normal, time(n);
  std::vector<uint8_t> mode(n), on_joint(n);
  std::vector<int64_t> step(n), ids;
  normal.reserve(3 * n);
  ids.reserve(2 * n);
  d.points.reserve(3 * kCrackDiscSides * n);
  for (size_t k = 0; k < n; ++k) {
    const Crack& c = m.cracks[k];
    Vec3 nrm = c.normal;
    if (!(nrm.norm() > 0.0) || !nrm.allFinite()) nrm = Vec3::UnitZ();
    nrm.normalize();
    Vec3 u, v;
    basis(nrm, u, v);
    const int64_t first = static_cast<int64_t>(d.point_count());
    for (int s = 0; s < kCrackDiscSides; ++s) {
      const double t = 2.0 * std::numbers::pi * s / kCrackDiscSides;
      put(d.points, c.position + c.size * (std::cos(t) * u + std::sin(t) * v));
      d.polys.connectivity.push_back(first + s);
    }
    d.polys.offsets.push_back(static_cast<int64_t>(d.polys.connectivity.size()));
    mode[k] = static_cast<uint8_t>(c.mode);
    size[k] = c.size;
    put(normal, c.normal);
    on_joint[k] = c.on_joint ? 1 : 0;
    time[k] = c.time;
    step[k] = c.step;
    ids.push_back(c.id_i);
    ids.push_back(c.id_j);
  }
  d.cell_data.push_back({"mode", 1, mode});
  d.cell_data.push_back({"size_m", 1, size});
  d.cell_data.push_back({"normal", 3, normal});
  d.cell_data.push_back({"on_joint", 1, on_joint});
  d.cell_data.push_back({"time_s", 1, time});
  d.cell_data.push_back({"step", 1, step});
  d.cell_data.push_back({"particle_ids", 2, ids});
  return d;
}

vtk::PolyData walls_polydata(const Model& m) {
  vtk::PolyData d;
  const size_t n = m.walls.size();
  // Infinite planes: squares centred on the particles' centre projected on the plane, as wide
  // as the particles' bounding box diagonal.
  Vec3 centre = Vec3::Zero();
  double half = 1.0;
  if (m.particles.size() > 0) {
    const auto b = particle_bounds(m.particles);
    centre = Vec3((b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2);
    half = Vec3(b[1] - b[0], b[3] - b[2], b[5] - b[4]).norm();
  }
  std::vector<double> normal, force, stress(n), velocity;
  std::vector<uint8_t> finite(n), names;
  std::vector<int64_t> contacts(n);
  for (size_t k = 0; k < n; ++k) {
    const Wall& w = m.walls[k];
    Vec3 c = w.point, u = w.axis_u, v = w.axis_v();
    double hu = w.half_u, hv = w.half_v;
    if (!w.finite) {
      c = centre - w.distance(centre) * w.normal;
      basis(w.normal.normalized(), u, v);
      hu = hv = half;
    }
    const int64_t first = static_cast<int64_t>(d.point_count());
    if (w.curved()) {
      // A jaw: one polygon along its arc on one end and back on the other; it projects on
      // the apex's tangent plane as a rectangle, which ParaView triangulates cleanly.
      const Vec3 axis_centre = w.point + w.jaw_radius * w.normal;
      const double length = w.finite ? w.half_u : 0.5 * half;
      const Vec3 mid = axis_centre + (centre - axis_centre).dot(w.axis_u) * w.axis_u;
      const int arc = 24;
      for (int end = -1; end <= 1; end += 2)
        for (int s = 0; s <= arc; ++s) {
          const double t = -end * w.jaw_half_angle * (2.0 * s / arc - 1.0);
          put(d.points, mid + end * length * w.axis_u +
                            w.jaw_radius * (std::sin(t) * w.axis_v() - std::cos(t) * w.normal));
        }
      for (int s = 0; s < 2 * (arc + 1); ++s) d.polys.connectivity.push_back(first + s);
    } else {
      put(d.points, c - hu * u - hv * v);
      put(d.points, c + hu * u - hv * v);
      put(d.points, c + hu * u + hv * v);
      put(d.points, c - hu * u + hv * v);
      for (int s = 0; s < 4; ++s) d.polys.connectivity.push_back(first + s);
    }
    d.polys.offsets.push_back(static_cast<int64_t>(d.polys.connectivity.size()));
    put(normal, w.normal);
    put(force, w.force);
    stress[k] = w.normal_stress();
    put(velocity, w.velocity);
    finite[k] = w.finite ? 1 : 0;
    contacts[k] = w.contacts;
    names.insert(names.end(), w.name.begin(), w.name.end());
    names.push_back('\n');
  }
  d.cell_data.push_back({"normal", 3, normal});
  d.cell_data.push_back({"force_N", 3, force});
  d.cell_data.push_back({"normal_stress_Pa", 1, stress});
  d.cell_data.push_back({"velocity_m_per_s", 3, velocity});
  d.cell_data.push_back({"finite", 1, finite});
  d.cell_data.push_back({"contacts", 1, contacts});
  d.field_data.push_back({std::string(state_array::wall_names.name), 1, names});
  return d;
}

vtk::PolyData surface_polydata(const Model& m, double damage_band_m) {
  vtk::PolyData d;
  if (!m.joint) {
    d.cell_data.push_back({"damage_per_m2", 1, std::vector<double>{}});
    d.cell_data.push_back({"crack_count", 1, std::vector<int64_t>{}});
    d.cell_data.push_back({"area_m2", 1, std::vector<double>{}});
    d.cell_data.push_back({"contact", 1, std::vector<int32_t>{}});
    return d;
  }
  const TriangleMesh& mesh = m.joint->mesh;
  for (const Vec3& v : mesh.vertices) put(d.points, v);
  std::vector<double> area(mesh.triangle_count());
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    for (uint32_t v : mesh.triangles[t]) d.polys.connectivity.push_back(v);
    d.polys.offsets.push_back(static_cast<int64_t>(d.polys.connectivity.size()));
    area[t] = mesh.area(t);
  }
  const double band = damage_band_m > 0.0 ? damage_band_m : default_damage_band(m.particles.r);
  const std::vector<int64_t> counts = crack_counts(mesh, m.cracks, band);
  d.cell_data.push_back({"damage_per_m2", 1, damage_per_m2(mesh, counts)});
  d.cell_data.push_back({"crack_count", 1, counts});
  d.cell_data.push_back({"area_m2", 1, area});
  // The contact map: 1 in contact, 0 not, -1 outside the part the two halves share.
  const ContactMap contact = joint_contact_map(m);
  d.cell_data.push_back(
      {"contact", 1, std::vector<int32_t>(contact.state.begin(), contact.state.end())});
  return d;
}

fs::path companion_path(const fs::path& stem, const std::string& part) {
  fs::path base = stem;
  if (base.extension() == ".vtp") base.replace_extension();
  base += "." + part + ".vtp";
  return base;
}

std::vector<fs::path> write_companions(const fs::path& stem, const Model& m, double damage_band_m) {
  // Everything is built first, so a bad model fails before any file is written.
  const std::array<vtk::PolyData, 5> parts = {bonds_polydata(m), joints_polydata(m),
                                              cracks_polydata(m), walls_polydata(m),
                                              surface_polydata(m, damage_band_m)};
  std::vector<fs::path> written;
  for (size_t k = 0; k < parts.size(); ++k) {
    written.push_back(companion_path(stem, kParts[k]));
    vtk::write_vtp(written.back(), parts[k]);
  }
  return written;
}

std::vector<fs::path> write_companion_collections(const fs::path& collection_stem,
                                                  const std::vector<CompanionFrame>& frames) {
  const fs::path folder = fs::absolute(collection_stem).parent_path();
  std::vector<fs::path> written;
  for (const char* part : kParts) {
    std::vector<vtk::CollectionEntry> entries;
    entries.reserve(frames.size());
    for (const CompanionFrame& f : frames) {
      const fs::path file = fs::absolute(companion_path(f.stem, part)).lexically_normal();
      entries.push_back({f.time, file.lexically_relative(folder.lexically_normal()).string()});
    }
    fs::path pvd = collection_stem;
    pvd += std::string(".") + part + ".pvd";
    vtk::write_pvd(pvd, entries);
    written.push_back(pvd);
  }
  return written;
}

} // namespace rj::paraview
