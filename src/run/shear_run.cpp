#include "run/shear_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "io/atomic_directory.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_xml.hpp"
#include "joint/joint_surface.hpp"
#include "model/parameter_error.hpp"
#include "run/interrupt.hpp"
#include "state/model_state.hpp"
#include "state/paraview_export.hpp"

namespace rj {

const char* const shear_curve_header =
    "time_s,shear_displacement_m,normal_displacement_m,shear_stress_pa,normal_stress_pa,"
    "cracks_tension,cracks_shear,cracks_on_joint,joints_bonded,joints_sticking,joints_sliding,"
    "joints_open,wall_shear_stress_pa,platen_normal_stress_pa,gouge_particles,contact_area_ratio";

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int run_format = 3; // 2: curve rows of 15 values; 3: 16, the contact-area ratio

json options_json(const ShearRunOptions& o, bool series) {
  const DirectShear& t = o.test;
  return {{"rockjoint_shear_run", run_format},
          {"specimen", fs::absolute(o.specimen).string()},
          {"series", series},
          {"normal_stresses_pa", o.normal_stresses},
          {"normal_stiffness_pa_per_m", t.normal_stiffness},
          {"shear_displacement_m", t.shear_displacement},
          {"velocity_m_per_s", t.velocity},
          {"step_displacement_m", t.step_displacement},
          {"gap_m", t.gap},
          {"rows", t.rows},
          {"ramp_displacement_m", t.ramp_displacement},
          {"consolidation_tolerance", t.consolidation_tolerance},
          {"equilibrium_ratio", t.equilibrium_ratio},
          {"max_consolidation_steps", t.max_consolidation_steps},
          {"inertia_bound", t.inertia_bound},
          {"frames", o.frames},
          {"checkpoint_every", o.checkpoint_every},
          {"energy", o.energy}};
}

ShearRunOptions options_from(const json& j, const fs::path& file) {
  try {
    if (j.at("rockjoint_shear_run").get<int>() != run_format)
      throw std::runtime_error("unsupported run format");
    ShearRunOptions o;
    o.specimen = j.at("specimen").get<std::string>();
    o.normal_stresses = j.at("normal_stresses_pa").get<std::vector<double>>();
    DirectShear& t = o.test;
    t.normal_stiffness = j.at("normal_stiffness_pa_per_m").get<double>();
    t.shear_displacement = j.at("shear_displacement_m").get<double>();
    t.velocity = j.at("velocity_m_per_s").get<double>();
    t.step_displacement = j.at("step_displacement_m").get<double>();
    t.gap = j.at("gap_m").get<double>();
    t.rows = j.at("rows").get<int>();
    t.ramp_displacement = j.at("ramp_displacement_m").get<double>();
    t.consolidation_tolerance = j.at("consolidation_tolerance").get<double>();
    t.equilibrium_ratio = j.at("equilibrium_ratio").get<double>();
    t.max_consolidation_steps = j.at("max_consolidation_steps").get<int64_t>();
    t.inertia_bound = j.value("inertia_bound", 0.0); // absent before the quasi-static check
    if (!(t.inertia_bound >= 0.0)) throw std::runtime_error("bad inertia bound");
    o.frames = j.at("frames").get<int>();
    o.checkpoint_every = j.at("checkpoint_every").get<int64_t>();
    o.energy = j.value("energy", false); // absent before the energy budget
    if (o.normal_stresses.empty()) throw std::runtime_error("no normal stress");
    return o;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not a usable run description (" + e.what() + ")");
  }
}

json read_json(const fs::path& file) {
  if (!fs::exists(file)) throw std::runtime_error(file.string() + ": no such file");
  try {
    return json::parse(read_file(file));
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": corrupt JSON (" + e.what() + ")");
  }
}

void write_json(const fs::path& file, const json& j) {
  write_file_atomic(file, j.dump(2) + "\n");
}

std::vector<double> row_values(const ShearRow& r) {
  return {r.time,
          r.shear_displacement,
          r.normal_displacement,
          r.shear_stress,
          r.normal_stress,
          static_cast<double>(r.cracks_tension),
          static_cast<double>(r.cracks_shear),
          static_cast<double>(r.cracks_on_joint),
          static_cast<double>(r.joints_bonded),
          static_cast<double>(r.joints_sticking),
          static_cast<double>(r.joints_sliding),
          static_cast<double>(r.joints_open),
          r.wall_shear_stress,
          r.platen_normal_stress,
          static_cast<double>(r.gouge_particles),
          r.contact_area_ratio};
}

ShearRow row_from(const std::vector<double>& v) {
  if (v.size() != 16) throw std::runtime_error("a curve row needs 16 values");
  ShearRow r;
  r.time = v[0], r.shear_displacement = v[1], r.normal_displacement = v[2];
  r.shear_stress = v[3], r.normal_stress = v[4];
  r.cracks_tension = static_cast<int64_t>(v[5]), r.cracks_shear = static_cast<int64_t>(v[6]);
  r.cracks_on_joint = static_cast<int64_t>(v[7]), r.joints_bonded = static_cast<int64_t>(v[8]);
  r.joints_sticking = static_cast<int64_t>(v[9]), r.joints_sliding = static_cast<int64_t>(v[10]);
  r.joints_open = static_cast<int64_t>(v[11]);
  r.wall_shear_stress = v[12], r.platen_normal_stress = v[13];
  r.gouge_particles = static_cast<int64_t>(v[14]);
  r.contact_area_ratio = v[15];
  return r;
}

json progress_json(const ShearProgress& s) {
  json rows = json::array();
  for (const ShearRow& r : s.rows) rows.push_back(row_values(r));
  return {{"phase", static_cast<int>(s.phase)},
          {"phase_steps", s.phase_steps},
          {"window_stress_pa", s.window_stress},
          {"window_joint_stress_pa", s.window_joint_stress},
          {"row_sums", s.row_sums},
          {"row_steps", s.row_steps},
          {"unloaded_from_m", s.unloaded_from},
          {"velocity_m_per_s", s.velocity},
          {"ramp_steps", s.ramp_steps},
          {"start_up_m", s.start_up},
          {"restarts", s.restarts},
          {"suspect_row", s.suspect_row},
          {"suspect_since_m", s.suspect_since},
          {"shear_start_time_s", s.shear_start_time},
          {"upper_start_x_m", s.upper_start_x},
          {"platen_start_z_m", s.platen_start_z},
          {"lower_length_m", s.lower_length},
          {"width_m", s.width},
          {"cracks_before", s.cracks_before},
          {"rows_done", s.rows_done},
          {"rows", rows}};
}

ShearProgress progress_from(const json& j, const fs::path& file) {
  try {
    ShearProgress s;
    const int phase = j.at("phase").get<int>();
    if (phase < 0 || phase > 2) throw std::runtime_error("unknown phase");
    s.phase = static_cast<ShearProgress::Phase>(phase);
    s.phase_steps = j.at("phase_steps").get<int64_t>();
    s.window_stress = j.at("window_stress_pa").get<double>();
    s.window_joint_stress = j.at("window_joint_stress_pa").get<double>();
    s.row_sums = j.at("row_sums").get<std::array<double, 6>>();
    s.row_steps = j.at("row_steps").get<int64_t>();
    s.unloaded_from = j.at("unloaded_from_m").get<double>();
    s.velocity = j.at("velocity_m_per_s").get<double>();
    s.ramp_steps = j.at("ramp_steps").get<int64_t>();
    s.start_up = j.value("start_up_m", 0.0); // absent before the quasi-static check
    s.restarts = j.value("restarts", 0);
    s.suspect_row = j.value("suspect_row", -1);
    s.suspect_since = j.value("suspect_since_m", 0.0);
    s.shear_start_time = j.at("shear_start_time_s").get<double>();
    s.upper_start_x = j.at("upper_start_x_m").get<double>();
    s.platen_start_z = j.at("platen_start_z_m").get<double>();
    s.lower_length = j.at("lower_length_m").get<double>();
    s.width = j.at("width_m").get<double>();
    s.cracks_before = j.at("cracks_before").get<int64_t>();
    s.rows_done = j.at("rows_done").get<int>();
    for (const auto& r : j.at("rows")) s.rows.push_back(row_from(r.get<std::vector<double>>()));
    if (static_cast<int>(s.rows.size()) != s.rows_done) throw std::runtime_error("rows missing");
    if (s.suspect_row < -1 || s.suspect_row >= s.rows_done)
      throw std::runtime_error("the suspect peak is no row");
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": corrupt checkpoint (" + e.what() + ")");
  }
}

std::string curve_csv(const std::vector<ShearRow>& rows) {
  std::string out = std::string(shear_curve_header) + "\n";
  char line[512];
  for (const ShearRow& r : rows) {
    std::snprintf(line, sizeof line,
                  "%.9g,%.9g,%.9g,%.9g,%.9g,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%.9g,%.9g,%ld,%.6f\n",
                  r.time, r.shear_displacement, r.normal_displacement, r.shear_stress,
                  r.normal_stress, static_cast<long>(r.cracks_tension),
                  static_cast<long>(r.cracks_shear), static_cast<long>(r.cracks_on_joint),
                  static_cast<long>(r.joints_bonded), static_cast<long>(r.joints_sticking),
                  static_cast<long>(r.joints_sliding), static_cast<long>(r.joints_open),
                  r.wall_shear_stress, r.platen_normal_stress, static_cast<long>(r.gouge_particles),
                  r.contact_area_ratio);
    out += line;
  }
  return out;
}

// The energy budget since the test began (J): what the walls put in and where it went.
json energy_json(const EnergyLedger& e) {
  return {{"boundary_work_j", e.boundary_work},
          {"kinetic_change_j", e.kinetic - e.kinetic_start},
          {"strain_change_j", e.strain - e.strain_start},
          {"friction_j", e.friction},
          {"bond_breakage_j", e.bond_breakage},
          {"damping_j", e.damping},
          {"imbalance_j", e.imbalance()},
          {"relative_imbalance", e.boundary_work != 0.0 ? e.imbalance() / e.boundary_work : 0.0}};
}

json summary_json(const ShearSummary& s, const ShearRunOptions& o, const ShearProgress& p,
                  double joint_area, const EnergyLedger& energy) {
  json j = {{"normal_stress_pa", s.normal_stress},
            {"normal_stiffness_pa_per_m", s.normal_stiffness},
            {"peak_shear_stress_pa", s.peak_shear_stress},
            {"peak_shear_displacement_m", s.peak_shear_displacement},
            {"peak_normal_stress_pa", s.peak_normal_stress},
            {"residual_shear_stress_pa", s.residual_shear_stress},
            {"residual_normal_stress_pa", s.residual_normal_stress},
            {"peak_dilation_angle_deg", s.peak_dilation_angle},
            {"final_normal_displacement_m", s.final_normal_displacement},
            {"peak_friction_angle_deg",
             s.peak_normal_stress > 0.0
                 ? std::atan(s.peak_shear_stress / s.peak_normal_stress) * 180.0 / M_PI
                 : 0.0},
            {"cracks",
             {{"tension", s.cracks_tension},
              {"shear", s.cracks_shear},
              {"on_joint", s.cracks_on_joint},
              {"off_joint", s.cracks_off_joint}}},
            {"gouge_particles", s.gouge_particles},
            {"peak_contact_area_ratio", s.peak_contact_area_ratio},
            {"peak_inertia_ratio", s.peak_inertia_ratio},
            {"quasi_static", o.test.inertia_bound > 0.0
                                 ? json(s.peak_inertia_ratio <= o.test.inertia_bound)
                                 : json(nullptr)},
            {"restarts", p.restarts},
            {"start_up_m", p.start_up},
            {"specimen", fs::absolute(o.specimen).string()},
            {"joint_area_m2", joint_area},
            {"box_length_m", p.lower_length},
            {"box_width_m", p.width},
            {"shear_displacement_m", o.test.shear_displacement},
            {"velocity_m_per_s", p.velocity},
            {"final_state", "final.vtp"},
            {"frames", o.frames > 0 ? "frames.pvd" : ""}};
  if (energy.on) j["energy"] = energy_json(energy);
  return j;
}

ShearSummary summary_from(const json& j, const fs::path& file) {
  try {
    ShearSummary s;
    s.normal_stress = j.at("normal_stress_pa").get<double>();
    s.normal_stiffness = j.at("normal_stiffness_pa_per_m").get<double>();
    s.peak_shear_stress = j.at("peak_shear_stress_pa").get<double>();
    s.peak_shear_displacement = j.at("peak_shear_displacement_m").get<double>();
    s.peak_normal_stress = j.at("peak_normal_stress_pa").get<double>();
    s.residual_shear_stress = j.at("residual_shear_stress_pa").get<double>();
    s.residual_normal_stress = j.at("residual_normal_stress_pa").get<double>();
    s.peak_dilation_angle = j.at("peak_dilation_angle_deg").get<double>();
    s.final_normal_displacement = j.at("final_normal_displacement_m").get<double>();
    const json& c = j.at("cracks");
    s.cracks_tension = c.at("tension").get<int64_t>();
    s.cracks_shear = c.at("shear").get<int64_t>();
    s.cracks_on_joint = c.at("on_joint").get<int64_t>();
    s.cracks_off_joint = c.at("off_joint").get<int64_t>();
    s.gouge_particles = j.value("gouge_particles", int64_t{0}); // absent before run format 2
    s.peak_contact_area_ratio = j.value("peak_contact_area_ratio", 0.0); // before format 3
    s.peak_inertia_ratio = j.value("peak_inertia_ratio", 0.0); // before the quasi-static check
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": corrupt summary (" + e.what() + ")");
  }
}

// Area of the joint surface over the lower half's footprint (triangles by their centroids).
double joint_area_of(const Model& m) {
  if (!m.joint) return 0.0;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (const Wall& w : m.walls) {
    if (w.name == "lower x-") x0 = w.point.x();
    if (w.name == "lower x+") x1 = w.point.x();
    if (w.name == "lower y-") y0 = w.point.y();
    if (w.name == "lower y+") y1 = w.point.y();
  }
  const TriangleMesh& s = m.joint->mesh;
  double area = 0.0;
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const Vec3 c = (s.corner(t, 0) + s.corner(t, 1) + s.corner(t, 2)) / 3.0;
    if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) area += s.area(t);
  }
  return area;
}

std::string duration(double seconds) {
  char buf[64];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

std::string checkpoint_state_name(int64_t step) {
  return "checkpoint-" + std::to_string(step) + ".vtp";
}

bool is_checkpoint_state(const std::string& name) {
  return name.starts_with("checkpoint") && name.ends_with(".vtp");
}

// Removes the checkpoint states other than keep (all of them when keep is empty).
void remove_checkpoint_states(const fs::path& dir, const std::string& keep) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_checkpoint_state(name) && name != keep) fs::remove(e.path(), ec);
  }
}

// A process killed while writing leaves its temporary (io/atomic_file.cpp) behind.
void remove_leftover_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".") && name.find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
  }
}

// The state the progress names, checked to be of the progress's step. (A checkpoint of an
// earlier version, without the name, is checkpoint.vtp.)
Model load_checkpoint_state(const fs::path& dir, const json& progress, const fs::path& file) {
  const std::string state =
      progress.contains("state") ? progress["state"].get<std::string>() : "checkpoint.vtp";
  if (state.find('/') != std::string::npos || !is_checkpoint_state(state))
    throw std::runtime_error(file.string() + ": corrupt checkpoint (bad state name)");
  if (!fs::exists(dir / state))
    throw std::runtime_error(file.string() + ": corrupt checkpoint (its state " + state +
                             " is missing)");
  Model m = load_model(dir / state);
  if (progress.contains("step") && progress["step"].get<int64_t>() != m.step)
    throw std::runtime_error(file.string() + ": corrupt checkpoint (the progress is of step " +
                             std::to_string(progress["step"].get<int64_t>()) + ", its state " +
                             state + " of step " + std::to_string(m.step) + ")");
  return m;
}

// Row index of each frame: frames + 1 of them, the first when shear begins.
int frame_row(int f, int frames, int rows) {
  return static_cast<int>(std::lround(static_cast<double>(f) * (rows - 1) / frames));
}

struct Budget {
  int64_t left = 0;             // steps before stopping; <= 0: no limit
  int64_t stopped_at_step = -1; // the step of the checkpoint a stop left
  bool limited() const { return left > 0; }
};

// One normal stress's run in its own directory: its model, its progress and the files it
// keeps there.
struct MemberRun {
  fs::path dir;
  const ShearRunOptions& o;
  std::string tag; // "sigma_n 5MPa: ", before each log line
  Model m;
  ShearProgress s;

  fs::path progress_file() const { return dir / "checkpoint.json"; }
  fs::path restart_state_file() const { return dir / "consolidated.vtp"; }

  // One atomic unit: the state under a name that carries its step, then the progress that
  // names it, last; a crash between the two leaves the previous pair whole. Then the states
  // that no progress names any more go.
  void checkpoint() {
    const std::string state = checkpoint_state_name(m.step);
    save_model(dir / state, m);
    json progress = progress_json(s);
    progress["state"] = state;
    progress["step"] = m.step;
    if (s.restart_point) {
      // Where the quasi-static check begins the shear again: written once, before the
      // progress that names it.
      if (!fs::exists(restart_state_file()))
        save_model(restart_state_file(), s.restart_point->model);
      progress["restart_point"] = progress_json(s.restart_point->progress);
      progress["restart_point"]["step"] = s.restart_point->model.step;
    }
    write_json(progress_file(), progress);
    remove_checkpoint_states(dir, state);
    write_file_atomic(dir / "curve.csv", curve_csv(s.rows));
  }

  std::shared_ptr<const ShearRestartPoint> load_restart_point(const json& progress) const {
    if (!fs::exists(restart_state_file()))
      throw std::runtime_error(progress_file().string() +
                               ": corrupt checkpoint (its consolidated state " +
                               restart_state_file().string() + " is missing)");
    auto point = std::make_shared<ShearRestartPoint>();
    point->progress = progress_from(progress["restart_point"], progress_file());
    point->model = load_model(restart_state_file());
    if (point->model.step != progress["restart_point"].value("step", int64_t{-1}))
      throw std::runtime_error(progress_file().string() + ": corrupt checkpoint (" +
                               restart_state_file().string() + " is of another step)");
    return point;
  }

  // Frame f: the state, its ParaView companions (bonds, smooth joints, cracks, walls and the
  // surface as their own polydata beside it), and the collections over the frames so far.
  void write_frame(int f) {
    create_folder(dir / "frames");
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%04d.vtp", f);
    save_model(dir / name, m);
    paraview::write_companions(dir / name, m);
    std::vector<vtk::CollectionEntry> entries;
    std::vector<paraview::CompanionFrame> parts;
    for (int k = 0; k <= f; ++k) {
      std::snprintf(name, sizeof name, "frames/frame_%04d", k);
      const double t = s.rows[frame_row(k, o.frames, o.test.rows)].time;
      entries.push_back({t, std::string(name) + ".vtp"});
      parts.push_back({t, dir / name});
    }
    vtk::write_pvd(dir / "frames.pvd", entries);
    paraview::write_companion_collections(dir / "frames", parts);
  }

  // The run from its checkpoint, or from the specimen.
  void start(const ShearLog& log) {
    if (fs::exists(progress_file())) {
      const json progress = read_json(progress_file());
      s = progress_from(progress, progress_file());
      m = load_checkpoint_state(dir, progress, progress_file());
      if (progress.contains("restart_point")) s.restart_point = load_restart_point(progress);
      if (log) log(tag + "resuming at step " + std::to_string(m.step));
    } else {
      m = load_model(o.specimen);
      m.energy = EnergyLedger{.on = o.energy};
      s = start_direct_shear(m, o.test);
      if (log) log(tag + "consolidating");
    }
  }
};

// The progress line of a run; the time left is the steps left at the shear phase's pace so
// far in this process.
class ProgressLine {
public:
  std::string operator()(const Model& model, const ShearProgress& p, const DirectShear& spec) {
    const ShearRow r = read_shear_box(model, p);
    char line[256];
    if (p.phase == ShearProgress::Phase::consolidate) {
      std::snprintf(line, sizeof line, "consolidating: sigma_n %.3f / %.3f MPa, step %ld",
                    r.normal_stress / 1e6, spec.normal_stress / 1e6, static_cast<long>(model.step));
      return line;
    }
    if (shear_step_began_ < 0 || p.restarts != restarts_)
      shear_step_began_ = model.step, shear_began_ = Clock::now(), restarts_ = p.restarts;
    const double elapsed = std::chrono::duration<double>(Clock::now() - shear_began_).count();
    const int64_t done = model.step - shear_step_began_;
    const double eta = done > 0 ? elapsed / static_cast<double>(done) *
                                      static_cast<double>(shear_steps_left(model, spec, p))
                                : NAN;
    std::snprintf(line, sizeof line,
                  "shear %.3f / %.3f mm, tau %.3f MPa, sigma_n %.3f MPa, cracks %ld (on joint "
                  "%ld), left %s",
                  r.shear_displacement * 1e3, spec.shear_displacement * 1e3, r.shear_stress / 1e6,
                  r.normal_stress / 1e6, static_cast<long>(r.cracks_tension + r.cracks_shear),
                  static_cast<long>(r.cracks_on_joint), duration(eta).c_str());
    return line;
  }

private:
  Clock::time_point shear_began_ = Clock::now();
  int64_t shear_step_began_ = -1;
  int restarts_ = 0; // the pace is measured again when the shear begins again
};

// One normal stress in its own directory. Returns false when stopped early.
bool run_member(const fs::path& dir, const ShearRunOptions& o, Budget& budget, const ShearLog& log,
                ShearSummary& out) {
  const DirectShear& spec = o.test;
  const fs::path summary_file = dir / "summary.json";
  if (fs::exists(summary_file)) {
    out = summary_from(read_json(summary_file), summary_file);
    return true;
  }
  remove_leftover_temporaries(dir);
  MemberRun run{dir, o, "sigma_n " + normal_stress_dir_name(spec.normal_stress) + ": ", {}, {}};
  run.start(log);

  ShearEvents ev;
  auto last_print = Clock::now();
  ProgressLine progress_line;
  bool stopped = false;
  ev.phase_change = [&](const std::string& what) {
    if (log) log(run.tag + what);
  };
  ev.row = [&](const ShearRow&) {
    if (o.frames <= 0) return;
    const int index = run.s.rows_done - 1;
    for (int f = 0; f <= o.frames; ++f)
      if (frame_row(f, o.frames, spec.rows) == index) {
        run.write_frame(f);
        break;
      }
  };
  ev.after_step = [&](const Model& model, const ShearProgress& p) {
    if (o.checkpoint_every > 0 && model.step % o.checkpoint_every == 0 &&
        p.phase != ShearProgress::Phase::done)
      run.checkpoint();
    if (log &&
        std::chrono::duration<double>(Clock::now() - last_print).count() >= o.progress_seconds) {
      last_print = Clock::now();
      log(run.tag + progress_line(model, p, spec));
    }
    if ((budget.limited() && --budget.left == 0) || interrupt_signal() != 0) {
      stopped = true;
      return false;
    }
    return true;
  };
  try {
    run_direct_shear(run.m, spec, run.s, ev);
  } catch (const ShearInstability& e) {
    run.checkpoint(); // the state and the curve up to the instability, to look at
    throw ShearInstability(run.tag + e.what() + " (checkpoint and curve.csv in " + dir.string() +
                           ")");
  }
  if (stopped && run.s.phase != ShearProgress::Phase::done) {
    run.checkpoint();
    budget.stopped_at_step = run.m.step;
    if (log && interrupt_signal() == 0)
      log(run.tag + "stopped at step " + std::to_string(run.m.step) + ", checkpoint written");
    return false;
  }
  out = summarize_shear(run.s.rows, spec);
  write_file_atomic(dir / "curve.csv", curve_csv(run.s.rows));
  save_model(dir / "final.vtp", run.m);
  write_json(summary_file, summary_json(out, o, run.s, joint_area_of(run.m), run.m.energy));
  fs::remove(run.progress_file());
  remove_checkpoint_states(dir, "");
  fs::remove(run.restart_state_file());
  return true;
}

std::string series_csv(const std::vector<ShearSummary>& list,
                       const std::vector<std::string>& dirs) {
  std::string out =
      "normal_stress_pa,normal_stiffness_pa_per_m,peak_shear_stress_pa,peak_shear_displacement_m,"
      "residual_shear_stress_pa,peak_dilation_angle_deg,cracks_tension,cracks_shear,"
      "cracks_on_joint,run_dir\n";
  char line[512];
  for (size_t k = 0; k < list.size(); ++k) {
    const ShearSummary& s = list[k];
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%ld,%ld,%ld,%s\n",
                  s.normal_stress, s.normal_stiffness, s.peak_shear_stress,
                  s.peak_shear_displacement, s.residual_shear_stress, s.peak_dilation_angle,
                  static_cast<long>(s.cracks_tension), static_cast<long>(s.cracks_shear),
                  static_cast<long>(s.cracks_on_joint), dirs[k].c_str());
    out += line;
  }
  return out;
}

ShearOutcome run_dir(const fs::path& dir, const ShearRunOptions& o, const ShearLog& log,
                     int64_t stop_after, const ProcessShare& share) {
  Budget budget{stop_after};
  ShearOutcome outcome;
  const bool series = o.normal_stresses.size() > 1;
  std::vector<std::string> names;
  for (size_t k = 0; k < o.normal_stresses.size(); ++k) {
    if (!share.mine(k)) continue;
    const double sn = o.normal_stresses[k];
    ShearRunOptions one = o;
    one.test.normal_stress = sn;
    one.normal_stresses = {sn};
    const std::string name = series ? normal_stress_dir_name(sn) : ".";
    const fs::path member = series ? dir / name : dir;
    if (series && !fs::exists(member / "run.json")) {
      create_folder(member);
      write_json(member / "run.json", options_json(one, false));
    }
    ShearSummary summary;
    const bool done = run_member(member, one, budget, log, summary);
    if (done) outcome.summaries.push_back(summary), names.push_back(name);
    if (!done || (interrupt_signal() != 0 && k + 1 < o.normal_stresses.size())) {
      outcome.interrupted_by = interrupt_signal();
      outcome.stopped_at_step = done ? 0 : budget.stopped_at_step;
      if (share.alone()) return outcome;
      break; // the others wait at the barrier
    }
  }
  if (!share.alone()) {
    // The runs of the others, from their files: what one process would hold in memory.
    share.barrier();
    outcome.summaries.clear(), names.clear();
    for (double sn : o.normal_stresses) {
      const std::string name = series ? normal_stress_dir_name(sn) : ".";
      const fs::path file = dir / name / "summary.json";
      if (!fs::exists(file)) return outcome;
      outcome.summaries.push_back(summary_from(read_json(file), file)), names.push_back(name);
    }
    if (share.index != 0) {
      share.barrier(); // series.csv is written
      outcome.finished = true;
      return outcome;
    }
  }
  if (series) write_file_atomic(dir / "series.csv", series_csv(outcome.summaries, names));
  if (!share.alone()) share.barrier();
  outcome.finished = true;
  return outcome;
}

} // namespace

std::string normal_stress_dir_name(double sigma_n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%gMPa", sigma_n / 1e6);
  return buf;
}

ShearOutcome run_shear(const ShearRunOptions& options, const fs::path& dir, const ShearLog& log,
                       int64_t stop_after_steps, const ProcessShare& share) {
  if (options.normal_stresses.empty())
    throw ParameterError("normal_stresses", "no normal stress given");
  for (double sn : options.normal_stresses)
    if (!(sn > 0.0) || !std::isfinite(sn))
      throw ParameterError("normal_stresses", "every normal stress must be positive");
  for (size_t a = 0; a < options.normal_stresses.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (normal_stress_dir_name(options.normal_stresses[a]) ==
          normal_stress_dir_name(options.normal_stresses[b]))
        throw ParameterError("normal_stresses",
                             "the normal stress " +
                                 normal_stress_dir_name(options.normal_stresses[a]) +
                                 " is given twice");
  if (options.frames < 0)
    throw ParameterError("frames", "the number of frames must not be negative");
  if (options.frames > options.test.rows - 1)
    throw ParameterError("rows", "fewer curve rows than frames: raise the rows");
  if (options.checkpoint_every < 0)
    throw ParameterError("checkpoint_every", "the steps between checkpoints must not be negative");
  if (!fs::exists(options.specimen))
    throw std::runtime_error(options.specimen.string() + ": no such file");
  if (fs::exists(dir / "run.json"))
    throw ParameterError("run_directory", dir.string() + " holds a run already: resume it, or "
                                                         "choose another directory");
  // Check the specimen and the parameters before anything is written.
  {
    Model m = load_model(options.specimen);
    DirectShear t = options.test;
    t.normal_stress = options.normal_stresses.front();
    start_direct_shear(m, t);
  }
  // Every process has checked the folder before the first writes to it.
  if (!share.alone()) share.barrier();
  if (share.index == 0) {
    create_folder(dir);
    write_json(dir / "run.json", options_json(options, options.normal_stresses.size() > 1));
  }
  if (!share.alone()) share.barrier();
  return run_dir(dir, options, log, stop_after_steps, share);
}

ShearOutcome resume_shear(const fs::path& dir, const ShearLog& log, int64_t stop_after_steps,
                          const ProcessShare& share) {
  const fs::path file = dir / "run.json";
  if (!fs::exists(file))
    throw std::runtime_error(dir.string() + ": not a run directory (no run.json)");
  const ShearRunOptions o = options_from(read_json(file), file);
  const bool series = o.normal_stresses.size() > 1;
  bool finished = !series || fs::exists(dir / "series.csv");
  for (double sn : o.normal_stresses)
    finished =
        finished && fs::exists(dir / (series ? normal_stress_dir_name(sn) : ".") / "summary.json");
  // Every process has seen what was finished before any goes on.
  if (!share.alone()) share.barrier();
  ShearOutcome outcome = run_dir(dir, o, log, stop_after_steps, share);
  outcome.finished_before = finished;
  return outcome;
}

} // namespace rj
