#include "procedure/direct_shear.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "joint/contact_map.hpp"
#include "joint/joint_surface.hpp"
#include "model/parameter_error.hpp"
#include "solve/balance.hpp"
#include "solve/cycle.hpp"
#include "solve/neighbors.hpp"

namespace rj {
namespace {

struct Box {
  Vec3 lo, hi;
};

Box particle_box(const Particles& p) {
  Box b{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
  for (size_t k = 0; k < p.size(); ++k) {
    b.lo = b.lo.cwiseMin(p.x[k] - Vec3::Constant(p.r[k]));
    b.hi = b.hi.cwiseMax(p.x[k] + Vec3::Constant(p.r[k]));
  }
  return b;
}

bool is_upper_side(const std::string& name) {
  return name.rfind("upper ", 0) == 0;
}

const Wall& wall_named(const Model& m, const std::string& name) {
  for (const Wall& w : m.walls)
    if (w.name == name) return w;
  throw std::runtime_error("the model has no shear box (wall '" + name + "' missing)");
}

Wall& wall_named(Model& m, const std::string& name) {
  return const_cast<Wall&>(wall_named(static_cast<const Model&>(m), name));
}

double mean_radius(const Particles& p) {
  double s = 0.0;
  for (double r : p.r) s += r;
  return s / static_cast<double>(p.size());
}

double contact_area(const ShearProgress& s, double ds) {
  return std::max(s.lower_length - ds, 1e-3 * s.lower_length) * s.width;
}

// The platen's target for the current dilation.
double target_normal_stress(const DirectShear& spec, const ShearProgress& s, double dn) {
  if (s.phase != ShearProgress::Phase::shear) return spec.normal_stress;
  return spec.normal_stress + spec.normal_stiffness * dn;
}

void check(bool ok, const char* parameter, const std::string& what) {
  if (!ok) throw ParameterError(parameter, what);
}

} // namespace

double shear_velocity(const Model& m, const DirectShear& spec) {
  if (spec.velocity > 0.0) return spec.velocity;
  const double rmin = *std::min_element(m.particles.r.begin(), m.particles.r.end());
  const double per_step = spec.step_displacement > 0.0 ? spec.step_displacement : 5e-5 * rmin;
  return per_step / m.dt;
}

int64_t shear_steps_left(const Model& m, const DirectShear& spec, const ShearProgress& s) {
  if (s.phase != ShearProgress::Phase::shear || !(s.velocity > 0.0)) return 0;
  const double per_step = s.velocity * m.dt;
  // The smooth start covers half the distance full speed would in its steps.
  const double start_up = 0.5 * per_step * static_cast<double>(s.ramp_steps);
  const int64_t starting = std::max<int64_t>(0, s.ramp_steps - s.phase_steps);
  const double ds = wall_named(m, "upper x-").point.x() - s.upper_start_x;
  const double full = spec.shear_displacement - std::max(ds, starting > 0 ? start_up : ds);
  return starting + static_cast<int64_t>(std::max(0.0, full) / per_step);
}

ShearProgress start_direct_shear(Model& m, const DirectShear& spec) {
  check(std::isfinite(spec.normal_stress) && spec.normal_stress > 0.0, "normal_stress",
        "the normal stress must be positive");
  check(std::isfinite(spec.normal_stiffness) && spec.normal_stiffness >= 0.0, "normal_stiffness",
        "the normal stiffness must not be negative");
  check(std::isfinite(spec.shear_displacement) && spec.shear_displacement > 0.0,
        "shear_displacement", "the shear displacement must be positive");
  check(std::isfinite(spec.velocity) && spec.velocity >= 0.0, "velocity",
        "the velocity must not be negative");
  check(std::isfinite(spec.gap) && spec.gap >= 0.0, "gap", "the box gap must not be negative");
  check(spec.rows >= 2, "rows", "the curve needs at least 2 rows");
  check(std::isfinite(spec.inertia_bound) && spec.inertia_bound >= 0.0 && spec.inertia_bound < 1.0,
        "inertia_bound", "the inertia bound must be a fraction from 0 to below 1");
  check(spec.max_restarts >= 0, "max_restarts", "the restarts must not be negative");
  check(std::isfinite(spec.ramp_displacement) && spec.ramp_displacement >= 0.0 &&
            spec.ramp_displacement < spec.shear_displacement,
        "ramp_displacement",
        "the start-up displacement must be between 0 and the shear displacement");
  check(m.particles.size() > 0, "specimen", "the specimen has no particles");
  check(m.joint != nullptr, "specimen",
        "the specimen has no joint (insert one when the specimen is made)");
  check(m.walls.empty(), "specimen",
        "the specimen has walls already (is it a test in progress? resume that instead)");

  const Particles& p = m.particles;
  const Box box = particle_box(p);
  const Vec3 size = box.hi - box.lo;
  check(spec.shear_displacement < 0.5 * size.x(), "shear_displacement",
        "the shear displacement must be less than half the box's length");
  const Bounds sb = m.joint->mesh.bounds();
  // The walls have rims (Wall::touch): a gap of 2.5 largest radii keeps the grains of one
  // block, whose spheres reach up to a radius beyond the joint's height range, from the rims
  // of the other half's walls.
  const double gap = spec.gap > 0.0 ? spec.gap : 2.5 * *std::max_element(p.r.begin(), p.r.end());
  // The halves stop short of the joint's height range by half the gap each.
  const double lower_top = sb.min.z() - 0.5 * gap, upper_bottom = sb.max.z() + 0.5 * gap;
  check(lower_top > box.lo.z() + 2.0 * mean_radius(p) &&
            upper_bottom < box.hi.z() - 2.0 * mean_radius(p),
        "specimen",
        "the joint's height range and the box gap leave no room for the box halves: make the "
        "specimen taller");

  // Side walls a little wider than the specimen, so that particles at its edges stay held; the
  // upper half's reach far above the top so the dilating block stays inside.
  const double margin = 2.0 * mean_radius(p);
  const Vec3 c = 0.5 * (box.lo + box.hi);
  auto sides = [&](const std::string& half, double z0, double z1) {
    const double zc = 0.5 * (z0 + z1), hz = 0.5 * (z1 - z0);
    m.walls.push_back(Wall::rectangle(half + " x-", Vec3(box.lo.x(), c.y(), zc), Vec3::UnitX(),
                                      Vec3::UnitY(), 0.5 * size.y() + margin, hz));
    m.walls.push_back(Wall::rectangle(half + " x+", Vec3(box.hi.x(), c.y(), zc), -Vec3::UnitX(),
                                      Vec3::UnitY(), 0.5 * size.y() + margin, hz));
    m.walls.push_back(Wall::rectangle(half + " y-", Vec3(c.x(), box.lo.y(), zc), Vec3::UnitY(),
                                      Vec3::UnitX(), 0.5 * size.x() + margin, hz));
    m.walls.push_back(Wall::rectangle(half + " y+", Vec3(c.x(), box.hi.y(), zc), -Vec3::UnitY(),
                                      Vec3::UnitX(), 0.5 * size.x() + margin, hz));
  };
  sides("lower", box.lo.z() - margin, lower_top);
  sides("upper", upper_bottom, box.hi.z() + size.z());
  m.walls.push_back(Wall::plane("bottom", box.lo, Vec3::UnitZ()));
  Wall top = Wall::plane("top", box.hi, -Vec3::UnitZ());
  top.servo.active = true;
  top.servo.target_stress = spec.normal_stress;
  top.servo.relaxation = 0.2;
  top.servo.integral_gain = 2e-3; // the drift takes up what the feed-forward leaves
  // The platen rides with the block (a dead load), keeping a tenth of the proportional servo
  // to damp the block's bounce between it and the joint.
  top.servo.follow = 0.9;
  top.area = size.x() * size.y();
  m.walls.push_back(top);
  for (Wall& w : m.walls) {
    if (w.finite) w.area = 4.0 * w.half_u * w.half_v;
    w.friction = 0.0;
  }
  wall_named(m, "top").area = size.x() * size.y();
  rebuild_neighbors(m, true);
  // The servo's speed cap: no faster than the particles can follow.
  wall_named(m, "top").servo.max_speed = 1e-3 * mean_radius(p) / m.dt;

  ShearProgress s;
  s.lower_length = size.x();
  s.width = size.y();
  s.cracks_before = static_cast<int64_t>(m.cracks.size());
  return s;
}

namespace {

// Displacements and stresses of the box at this step (the part of a reading that is needed
// at every step: the curve's means and the consolidation's windows).
ShearRow read_stresses(const Model& m, const ShearProgress& s) {
  ShearRow r;
  const bool shearing = s.phase != ShearProgress::Phase::consolidate;
  const Wall& top = wall_named(m, "top");
  if (shearing) {
    r.time = m.time - s.shear_start_time;
    r.shear_displacement = wall_named(m, "upper x-").point.x() - s.upper_start_x;
    r.normal_displacement = top.point.z() - s.platen_start_z;
  }
  const double area = contact_area(s, r.shear_displacement);
  // The stresses the joint carries: every interaction between the blocks is a smooth joint or
  // goes through gouge, so those forces on the upper block are the whole load across the
  // joint, without the inertia of the blocks the walls also feel while they speed up.
  Vec3 across = m.gouge_load_on_upper;
  const Particles& p = m.particles;
  for (const SmoothJoint& j : m.smooth_joints) {
    if (j.state == JointState::open) continue;
    // On the upper block's grains; a gouge grain passes its load on through its contacts.
    const uint32_t up = p.side[j.j] > 0 ? j.j : j.i;
    if (p.flags[up] & gouge) continue;
    const Vec3 on_j = j.normal_force * j.normal + j.shear_force + j.edge_force;
    across += up == j.j ? on_j : Vec3(-on_j);
  }
  r.shear_stress = -across.x() / area;
  r.normal_stress = across.z() / area;
  // The same loads as the box feels them: its upper walls push the block along x, the platen
  // holds it down (each wall's force is the particles' push on it).
  Vec3 box = Vec3::Zero();
  for (const Wall& w : m.walls)
    if (is_upper_side(w.name) || w.name == "top") box += w.force;
  r.wall_shear_stress = -box.x() / area;
  r.platen_normal_stress = box.z() / area;
  return r;
}

} // namespace

ShearRow read_shear_box(const Model& m, const ShearProgress& s) {
  ShearRow r = read_stresses(m, s);
  for (size_t k = static_cast<size_t>(s.cracks_before); k < m.cracks.size(); ++k) {
    const Crack& c = m.cracks[k];
    r.cracks_tension += c.mode == CrackMode::tension;
    r.cracks_shear += c.mode == CrackMode::shear;
    r.cracks_on_joint += c.on_joint;
  }
  for (const SmoothJoint& j : m.smooth_joints) {
    r.joints_bonded += j.state == JointState::bonded;
    r.joints_sticking += j.state == JointState::sticking;
    r.joints_sliding += j.state == JointState::sliding;
    r.joints_open += j.state == JointState::open;
  }
  for (uint8_t f : m.particles.flags) r.gouge_particles += (f & gouge) != 0;
  r.contact_area_ratio = joint_contact_map(m).ratio();
  return r;
}

namespace {

// An S-shaped start over the start-up displacement d covers d in 2d / (v dt) steps.
int64_t start_up_steps(const ShearProgress& s, double dt) {
  return std::max<int64_t>(1, std::llround(2.0 * s.start_up / (s.velocity * dt)));
}

// The share of the platen's target that the upper block's inertia carried over a row: the
// joint and the platen hold the block between them, so what they differ by accelerates it.
double inertia_ratio(const ShearRow& r, const DirectShear& spec) {
  const double target = spec.normal_stress + spec.normal_stiffness * r.normal_displacement;
  return std::abs(r.normal_stress - r.platen_normal_stress) / target;
}

std::shared_ptr<const ShearRestartPoint> restart_point_of(const Model& m, const ShearProgress& s) {
  auto point = std::make_shared<ShearRestartPoint>();
  point->model = m;
  point->progress = s;
  return point;
}

// The peak row carried too much of the block's inertia and no row within the bound rose
// above it: the shear begins again from the consolidated state, more gently. A block thrown
// up the asperities during the start-up is thrown by the start (its speed at the onset of
// riding up), so the start-up doubles; later, the velocity halves. Returns the line that
// says so.
std::string begin_again(Model& m, const DirectShear& spec, ShearProgress& s) {
  const ShearRow peak = s.rows[static_cast<size_t>(s.suspect_row)];
  const std::shared_ptr<const ShearRestartPoint> point = s.restart_point;
  ShearProgress next = point->progress;
  next.restart_point = point;
  next.restarts = s.restarts + 1;
  next.velocity = s.velocity;
  next.start_up = s.start_up;
  if (s.suspect_since < s.start_up && 2.0 * s.start_up <= 0.5 * spec.shear_displacement)
    next.start_up *= 2.0;
  else
    next.velocity *= 0.5;
  m = point->model;
  next.ramp_steps = start_up_steps(next, m.dt);
  std::ostringstream msg;
  msg.precision(3);
  msg << "the peak of " << peak.shear_stress / 1e6 << " MPa at " << peak.shear_displacement * 1e3
      << " mm carried the upper block's inertia, " << 100.0 * inertia_ratio(peak, spec)
      << "% of sigma_n (bound " << 100.0 * spec.inertia_bound
      << "%): shearing again from the consolidated state at " << next.velocity
      << " m/s with a start-up of " << next.start_up * 1e3 << " mm";
  s = std::move(next);
  return msg.str();
}

} // namespace

void run_direct_shear(Model& m, const DirectShear& spec, ShearProgress& s,
                      const ShearEvents& events) {
  using Phase = ShearProgress::Phase;
  Wall* top = &wall_named(m, "top"); // found again when the model is restored
  const double row_step = spec.shear_displacement / (spec.rows - 1);
  while (s.phase != Phase::done) {
    if (s.phase == Phase::consolidate) {
      step(m);
      ++s.phase_steps;
      // Judged on the means over windows of 100 steps (the platen and the block oscillate a
      // little about the target) of the stress on the platen and of the stress the joint
      // carries, which differ while the block still bounces, and on the unbalanced force
      // ratio at the window's end.
      constexpr int window = 100;
      s.window_stress += top->normal_stress();
      s.window_joint_stress += read_stresses(m, s).normal_stress;
      bool settled = false;
      if (s.phase_steps % window == 0) {
        const double tolerance = spec.consolidation_tolerance * spec.normal_stress;
        const double platen = s.window_stress / window, joint = s.window_joint_stress / window;
        s.window_stress = s.window_joint_stress = 0.0;
        settled = std::abs(platen - spec.normal_stress) < tolerance &&
                  std::abs(joint - spec.normal_stress) < tolerance &&
                  unbalanced_force_ratio(m) < spec.equilibrium_ratio;
      }
      if (settled) {
        s.phase = Phase::shear;
        s.phase_steps = 0;
        s.velocity = shear_velocity(m, spec);
        s.start_up =
            spec.ramp_displacement > 0.0 ? spec.ramp_displacement : 0.5 * mean_radius(m.particles);
        s.ramp_steps = start_up_steps(s, m.dt);
        s.shear_start_time = m.time;
        s.upper_start_x = wall_named(m, "upper x-").point.x();
        s.platen_start_z = top->point.z();

        if (events.phase_change) {
          std::ostringstream msg;
          msg << "consolidated to " << top->normal_stress() / 1e6 << " MPa in " << m.step
              << " steps; shearing at " << s.velocity << " m/s";
          events.phase_change(msg.str());
        }
        const ShearRow first = read_shear_box(m, s);
        s.rows.push_back(first);
        s.rows_done = 1;
        if (spec.inertia_bound > 0.0) s.restart_point = restart_point_of(m, s);
        if (events.row) events.row(first);
      } else if (s.phase_steps >= spec.max_consolidation_steps) {
        std::ostringstream msg;
        msg << "consolidation did not reach " << spec.normal_stress / 1e6 << " MPa within "
            << spec.max_consolidation_steps << " steps (at " << top->normal_stress() / 1e6
            << " MPa, unbalanced force ratio " << unbalanced_force_ratio(m) << ")";
        throw std::runtime_error(msg.str());
      }
    } else {
      // CNS: the platen's target follows the dilation; the corrected area follows the shear.
      const double ds = wall_named(m, "upper x-").point.x() - s.upper_start_x;
      const double dn = top->point.z() - s.platen_start_z;
      top->area = contact_area(s, ds);
      top->servo.target_stress = target_normal_stress(spec, s, dn);
      // The upper half speeds up smoothly (no jerk): a sudden start shakes the block, and the
      // block's inertia while it speeds up shows as a false early peak. The shorter the
      // start-up, the larger that error (it goes as v^2 / ramp), so the peak of a test that
      // is quasi-static hardly changes when the velocity is halved.
      const double ramped =
          std::min(1.0, static_cast<double>(s.phase_steps + 1) / static_cast<double>(s.ramp_steps));
      const double speed = s.velocity * 0.5 * (1.0 - std::cos(std::numbers::pi * ramped));
      for (Wall& w : m.walls)
        if (is_upper_side(w.name)) w.velocity = Vec3(speed, 0.0, 0.0);
      step(m);
      ++s.phase_steps;
      const ShearRow at = read_stresses(m, s);
      s.row_sums[0] += at.shear_displacement, s.row_sums[1] += at.normal_displacement;
      s.row_sums[2] += at.shear_stress, s.row_sums[3] += at.normal_stress;
      s.row_sums[4] += at.wall_shear_stress, s.row_sums[5] += at.platen_normal_stress;
      ++s.row_steps;
      if (at.shear_displacement >= s.rows_done * row_step * (1.0 - 1e-12)) {
        // The counts (cracks, joint states) only when a row is recorded.
        ShearRow now = read_shear_box(m, s);
        const double n = static_cast<double>(s.row_steps);
        now.shear_displacement = s.row_sums[0] / n, now.normal_displacement = s.row_sums[1] / n;
        now.shear_stress = s.row_sums[2] / n, now.normal_stress = s.row_sums[3] / n;
        now.wall_shear_stress = s.row_sums[4] / n, now.platen_normal_stress = s.row_sums[5] / n;
        s.row_sums = {};
        s.row_steps = 0;
        const bool new_peak = std::all_of(s.rows.begin(), s.rows.end(), [&](const ShearRow& r) {
          return r.shear_stress < now.shear_stress;
        });
        s.rows.push_back(now);
        ++s.rows_done;
        if (events.row) events.row(now);
        if (new_peak && inertia_ratio(now, spec) > spec.inertia_bound) {
          if (s.suspect_row < 0) s.suspect_since = now.shear_displacement;
          s.suspect_row = s.rows_done - 1;
        } else if (new_peak) {
          s.suspect_row = -1;
        }
        // A peak the block's inertia made stands unless a clean row soon rises above it.
        const bool suspect_stands =
            s.suspect_row >= 0 &&
            (s.rows_done >= spec.rows ||
             now.shear_displacement - s.suspect_since > 0.5 * mean_radius(m.particles));
        if (suspect_stands && spec.inertia_bound > 0.0 && s.restart_point &&
            s.restarts < spec.max_restarts) {
          const std::string why = begin_again(m, spec, s);
          top = &wall_named(m, "top");
          if (events.phase_change) events.phase_change(why);
          if (events.row) events.row(s.rows.front());
          continue;
        }
        const bool unloaded = now.normal_stress < 0.05 * top->servo.target_stress;
        if (!unloaded || s.phase_steps <= s.ramp_steps) {
          s.unloaded_from = -1.0;
        } else if (s.unloaded_from < 0.0) {
          s.unloaded_from = now.shear_displacement;
        } else if (now.shear_displacement - s.unloaded_from > mean_radius(m.particles)) {
          std::ostringstream msg;
          msg << "the joint lost its load from " << s.unloaded_from * 1e3 << " to "
              << now.shear_displacement * 1e3 << " mm of shear (sigma_n " << now.normal_stress / 1e6
              << " MPa against " << top->servo.target_stress / 1e6
              << " MPa): the upper block fell or jumped, an instability, so the test stopped";
          throw ShearInstability(msg.str());
        }
      }
      if (s.rows_done >= spec.rows) {
        s.phase = Phase::done;
        for (Wall& w : m.walls) w.velocity.setZero();
        top->servo.active = false;
        if (events.phase_change) events.phase_change("sheared");
        break;
      }
    }
    if (events.after_step && !events.after_step(m, s)) return;
  }
}

ShearSummary summarize_shear(const std::vector<ShearRow>& rows, const DirectShear& spec) {
  ShearSummary out;
  out.normal_stress = spec.normal_stress;
  out.normal_stiffness = spec.normal_stiffness;
  if (rows.empty()) return out;
  size_t peak = 0;
  for (size_t k = 0; k < rows.size(); ++k)
    if (rows[k].shear_stress > rows[peak].shear_stress) peak = k;
  out.peak_shear_stress = rows[peak].shear_stress;
  out.peak_shear_displacement = rows[peak].shear_displacement;
  out.peak_normal_stress = rows[peak].normal_stress;
  const double end = rows.back().shear_displacement;
  double tau = 0.0, sigma = 0.0;
  int count = 0;
  for (const ShearRow& r : rows)
    if (r.shear_displacement >= 0.9 * end) tau += r.shear_stress, sigma += r.normal_stress, ++count;
  out.residual_shear_stress = count ? tau / count : 0.0;
  out.residual_normal_stress = count ? sigma / count : 0.0;
  const size_t window = std::max<size_t>(5, rows.size() / 20);
  double steepest = -INFINITY;
  for (size_t a = 0; a + window <= rows.size(); ++a) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t k = a; k < a + window; ++k) {
      const double x = rows[k].shear_displacement, y = rows[k].normal_displacement;
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double n = static_cast<double>(window), den = n * sxx - sx * sx;
    if (den > 0.0) steepest = std::max(steepest, (n * sxy - sx * sy) / den);
  }
  out.peak_dilation_angle =
      std::isfinite(steepest) ? std::atan(steepest) * 180.0 / std::numbers::pi : 0.0;
  out.final_normal_displacement = rows.back().normal_displacement;
  const ShearRow& last = rows.back();
  out.cracks_tension = last.cracks_tension;
  out.cracks_shear = last.cracks_shear;
  out.cracks_on_joint = last.cracks_on_joint;
  out.cracks_off_joint = last.cracks_tension + last.cracks_shear - last.cracks_on_joint;
  out.gouge_particles = last.gouge_particles;
  out.peak_contact_area_ratio = rows[peak].contact_area_ratio;
  out.peak_inertia_ratio = inertia_ratio(rows[peak], spec);
  return out;
}

} // namespace rj
