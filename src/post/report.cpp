#include "post/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/material_file.hpp"

namespace rj::post {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json();
}

// 15 significant digits (what a double holds exactly in decimal) for machine-read files.
std::string exact(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

// Human precision for the page.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A value the tests and scripts can find: <span class="value" data-key=KEY data-value=EXACT>.
std::string value_span(const std::string& key, double v, int decimals) {
  return "<span class=\"value\" data-key=\"" + key + "\" data-value=\"" + exact(v) + "\">" +
         fixed(v, decimals) + "</span>";
}

json residuals_json(const std::vector<double>& r) {
  json a = json::array();
  for (double x : r) a.push_back(finite_or_null(x));
  return a;
}

json prediction_json(const PredictionErrors& p) {
  return {{"shear_stress_pa", residuals_json(p.shear_stress_pa)},
          {"residuals_pa", residuals_json(p.residuals_pa)},
          {"errors", residuals_json(p.errors)},
          {"rms_pa", p.rms_pa},
          {"max_abs_error", p.max_abs_error}};
}

} // namespace

SurfaceRoughness read_surface_report(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw std::runtime_error(file.string() + ": no such file");
  json j;
  try {
    j = json::parse(read_file(file));
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  auto number_in = [&](const json& o, const char* key, const std::string& where) {
    const auto it = o.find(key);
    if (!o.is_object() || it == o.end())
      throw std::runtime_error(file.string() + ": missing key '" + where + key +
                               "' (is it a surface roughness report from rj-import?)");
    if (!it->is_number() || !std::isfinite(it->get<double>()))
      throw std::runtime_error(file.string() + ": '" + where + key + "' is not a finite number");
    return it->get<double>();
  };
  auto number = [&](const char* key) { return number_in(j, key, ""); };
  SurfaceRoughness s;
  s.file = file;
  s.z2 = number("z2_x");
  s.sampling_interval_m = number("sampling_interval_m");
  if (s.z2 < 0) throw std::runtime_error(file.string() + ": 'z2_x' is negative");
  s.jrc_unclamped = jrc_from_z2(s.z2);
  s.jrc = std::isnan(s.jrc_unclamped) ? 0.0 : std::clamp(s.jrc_unclamped, 0.0, 20.0);
  // The shear runs along +x: the rose's azimuth-0 entry.
  if (const auto rose = j.find("directional"); rose != j.end() && rose->is_array()) {
    for (size_t k = 0; k < rose->size(); ++k) {
      const json& d = (*rose)[k];
      const std::string where = "directional[" + std::to_string(k) + "].";
      if (std::abs(number_in(d, "azimuth_deg", where)) > 1e-6) continue;
      GrasselliRoughness g;
      g.a0 = number_in(d, "A0", where);
      g.theta_max = number_in(d, "theta_max_deg", where) * kDeg;
      g.c = number_in(d, "C", where);
      if (g.a0 < 0 || g.a0 > 1 || g.theta_max < 0 || g.theta_max >= std::numbers::pi / 2 || g.c < 0)
        throw std::runtime_error(file.string() + ": '" + where +
                                 "' holds A0, theta_max_deg or C out of range");
      s.directional = g;
      break;
    }
  }
  return s;
}

namespace {

template <class Criterion>
void fill_errors(const std::vector<EnvelopePoint>& points, Criterion& c) {
  for (const EnvelopePoint& p : points) {
    const double t = c.shear_stress(p.normal_stress_pa);
    c.shear_stress_pa.push_back(t);
    c.residuals_pa.push_back(p.shear_stress_pa - t);
    c.errors.push_back(t > 0 ? (p.shear_stress_pa - t) / t : NAN);
    if (std::isfinite(c.errors.back()))
      c.max_abs_error = std::max(c.max_abs_error, std::abs(c.errors.back()));
  }
  c.rms_pa = rms(c.residuals_pa);
}

// The values not given on the command line, from the material file, each with a note.
void take_from_material(PostOptions& o, std::vector<std::string>& notes) {
  if (o.material.empty()) return;
  const MaterialFile m = read_material_file(o.material);
  const std::string from = " from " + o.material.string();
  if (!o.jcs_pa) {
    if (m.calibration && m.calibration->ucs_mean > 0) {
      o.jcs_pa = m.calibration->ucs_mean;
      notes.push_back("JCS = " + exact(*o.jcs_pa) + " Pa: the UCS the calibration's seeds reached" +
                      from);
    } else
      notes.push_back("JCS: the material has no [calibration] UCS" + from);
  }
  if (!o.basic_friction) {
    o.basic_friction = std::atan(m.material.smooth_joint.friction);
    notes.push_back("phi_b = " + exact(*o.basic_friction / kDeg) +
                    " deg: atan of the smooth joint's friction" + from);
  }
  if (!o.tensile_pa) {
    if (m.calibration && m.calibration->tensile_mean) {
      o.tensile_pa = *m.calibration->tensile_mean;
      notes.push_back("sigma_t = " + exact(*o.tensile_pa) + " Pa: the " +
                      m.calibration->tensile_test + " tensile strength its seeds reached" + from);
    } else
      notes.push_back("sigma_t: the material was calibrated without a tensile target" + from +
                      " (give the tensile strength)");
  }
}

} // namespace

Analysis analyse(std::vector<Run> runs, const PostOptions& given) {
  Analysis a;
  a.options = given;
  take_from_material(a.options, a.notes);
  const PostOptions& options = a.options;
  std::stable_sort(runs.begin(), runs.end(), [](const Run& x, const Run& y) {
    return x.summary.normal_stress_pa < y.summary.normal_stress_pa;
  });
  a.runs = std::move(runs);
  for (const Run& r : a.runs)
    a.run_points.push_back({r.summary.envelope_normal_stress_pa(), r.summary.peak_shear_stress_pa});
  if (a.run_points.size() < 2)
    throw std::invalid_argument("the envelope needs at least 2 runs (Mohr-Coulomb fits c and "
                                "phi), got " +
                                std::to_string(a.run_points.size()));
  a.groups = group_by_normal_stress(a.runs);
  if (a.ensemble()) {
    for (const StressGroup& g : a.groups)
      a.points.push_back({g.envelope_normal_stress_pa.mean, g.peak_shear_stress_pa.mean});
    a.notes.push_back("seed ensembles: " + std::to_string(a.runs.size()) + " runs at " +
                      std::to_string(a.groups.size()) +
                      " normal stresses; the envelopes are fitted to the mean peak of each");
  } else {
    a.points = a.run_points;
  }
  if (a.points.size() < 2)
    throw std::invalid_argument("the envelope needs at least 2 normal stresses (Mohr-Coulomb "
                                "fits c and phi), got 1 (" +
                                std::to_string(a.runs.size()) + " runs)");
  a.mohr_coulomb = fit_mohr_coulomb(a.points);
  a.patton = fit_patton(a.points, options.basic_friction);
  if (!options.basic_friction)
    a.notes.push_back(
        "Patton: no basic friction angle given, so i is not separated from phi_b + i");

  if (a.mohr_coulomb.cohesion_pa < 0)
    a.notes.push_back("Mohr-Coulomb: negative cohesion " + exact(a.mohr_coulomb.cohesion_pa) +
                      " Pa (the points bend upwards)");
  if (a.patton.asperity_angle && *a.patton.asperity_angle < 0)
    a.notes.push_back("Patton: i < 0, the peaks lie below the basic friction line");
  if (options.jcs_pa && options.basic_friction) {
    a.barton = fit_barton(a.points, *options.jcs_pa, *options.basic_friction);
    if (a.barton->jrc < 0 || a.barton->jrc > 20)
      a.notes.push_back("Barton: the fitted JRC " + exact(a.barton->jrc) +
                        " lies outside the criterion's 0-20");
  } else
    a.notes.push_back(std::string("Barton fit skipped: no ") +
                      (!options.jcs_pa && !options.basic_friction
                           ? "JCS and no basic friction angle"
                           : (!options.jcs_pa ? "JCS" : "basic friction angle")));

  if (options.surface_report.empty()) {
    a.notes.push_back("no surface roughness report: JRC from Z2 and Grasselli's strength not "
                      "computed");
    return a;
  }
  a.surface = read_surface_report(options.surface_report);
  if (!(a.surface->z2 > 0)) {
    a.notes.push_back("JRC from Z2: Z2 = 0 (a planar surface); Barton's prediction skipped");
  } else if (a.barton) {
    BartonPrediction p;
    p.jrc = a.surface->jrc;
    p.jcs_pa = a.barton->jcs_pa;
    p.basic_friction = a.barton->basic_friction;
    fill_errors(a.points, p);
    a.barton_z2 = p;
  } else {
    a.notes.push_back(
        "Barton's strength from Z2 skipped: it needs the JCS and the basic friction angle");
  }
  if (a.surface->z2 > 0 && (a.surface->jrc_unclamped < 0 || a.surface->jrc_unclamped > 20))
    a.notes.push_back("JRC from Z2 = " + exact(a.surface->jrc_unclamped) +
                      " lies outside Barton's 0-20: clamped to " + exact(a.surface->jrc));

  const auto& d = a.surface->directional;
  if (!d)
    a.notes.push_back("Grasselli skipped: the surface report has no directional roughness at "
                      "azimuth 0 (re-run rj-import)");
  else if (!(d->a0 > 0 && d->theta_max > 0))
    a.notes.push_back("Grasselli skipped: no part of the surface faces the shear (A0 = 0)");
  else if (!options.tensile_pa || !options.basic_friction)
    a.notes.push_back(std::string("Grasselli skipped: no ") +
                      (!options.tensile_pa ? "tensile strength (given, or from a material "
                                             "calibrated with one)"
                                           : "basic friction angle"));
  else {
    GrasselliPrediction g;
    g.roughness = *d;
    g.tensile_pa = *options.tensile_pa;
    g.residual_friction = *options.basic_friction;
    g.schistosity = options.schistosity;
    fill_errors(a.points, g);
    a.grasselli = g;
  }
  return a;
}

json summary_json(const Analysis& a, const std::vector<Figure>& figures) {
  json runs = json::array();
  for (const Run& r : a.runs) {
    const RunSummary& s = r.summary;
    runs.push_back(
        {{"name", r.name},
         {"dir", r.dir.string()},
         {"specimen", s.specimen},
         {"normal_stress_pa", s.normal_stress_pa},
         {"normal_stiffness_pa_per_m", s.normal_stiffness_pa_per_m},
         {"peak_shear_stress_pa", s.peak_shear_stress_pa},
         {"peak_shear_displacement_m", s.peak_shear_displacement_m},
         {"residual_shear_stress_pa", s.residual_shear_stress_pa},
         {"peak_dilation_angle_deg", s.peak_dilation_angle_deg},
         {"peak_friction_angle_deg",
          std::atan2(s.peak_shear_stress_pa, s.envelope_normal_stress_pa()) / kDeg},
         {"cracks",
          {{"tension", s.cracks.tension},
           {"shear", s.cracks.shear},
           {"on_joint", s.cracks.on_joint},
           {"off_joint", s.cracks.off_joint}}},
         {"joint_area_m2", s.joint_area_m2},
         {"shear_displacement_m", s.shear_displacement_m},
         {"velocity_m_per_s", s.velocity_m_per_s},
         {"peak_contact_area_ratio", finite_or_null(s.peak_contact_area_ratio)},
         {"box_length_m", s.box_length_m > 0 ? json(s.box_length_m) : json()},
         {"curve_samples", r.curve.size()},
         {"final_state", r.final_state.empty() ? json() : json(r.final_state.string())}});
  }
  const MohrCoulombFit& mc = a.mohr_coulomb;
  const PattonFit& pt = a.patton;
  json fits = {
      {"mohr_coulomb",
       {{"cohesion_pa", mc.cohesion_pa},
        {"friction_angle_deg", mc.friction_angle / kDeg},
        {"residuals_pa", residuals_json(mc.residuals_pa)},
        {"rms_pa", mc.rms_pa},
        {"points", a.points.size()}}},
      {"patton",
       {{"total_angle_deg", pt.total_angle / kDeg},
        {"basic_friction_deg", pt.basic_friction ? json(*pt.basic_friction / kDeg) : json()},
        {"asperity_angle_deg", pt.asperity_angle ? json(*pt.asperity_angle / kDeg) : json()},
        {"residuals_pa", residuals_json(pt.residuals_pa)},
        {"rms_pa", pt.rms_pa},
        {"points", a.points.size()}}},
      {"barton", json()}};
  if (a.barton)
    fits["barton"] = {{"jrc", a.barton->jrc},
                      {"jcs_pa", a.barton->jcs_pa},
                      {"basic_friction_deg", a.barton->basic_friction / kDeg},
                      {"residuals_pa", residuals_json(a.barton->residuals_pa)},
                      {"rms_pa", a.barton->rms_pa},
                      {"points", a.points.size()}};
  json surface;
  if (a.surface)
    surface = {{"report", a.surface->file.string()},
               {"z2", a.surface->z2},
               {"sampling_interval_m", a.surface->sampling_interval_m},
               {"jrc_from_z2", a.surface->jrc},
               {"jrc_from_z2_unclamped", finite_or_null(a.surface->jrc_unclamped)},
               {"correlation", "Tse & Cruden 1979: JRC = 32.2 + 32.47 log10 Z2"}};
  if (a.surface && a.surface->directional) {
    const GrasselliRoughness& g = *a.surface->directional;
    surface["directional_x"] = {{"A0", g.a0},
                                {"theta_max_deg", g.theta_max / kDeg},
                                {"C", g.c},
                                {"theta_max_over_c_plus_1_deg", g.parameter() / kDeg}};
  }
  json predicted;
  if (a.barton_z2) {
    predicted = prediction_json(*a.barton_z2);
    predicted["jrc"] = a.barton_z2->jrc;
  }
  json grasselli;
  if (a.grasselli) {
    grasselli = prediction_json(*a.grasselli);
    grasselli.update({{"theta_max_over_c_plus_1_deg", a.grasselli->roughness.parameter() / kDeg},
                      {"tensile_strength_pa", a.grasselli->tensile_pa},
                      {"residual_friction_deg", a.grasselli->residual_friction / kDeg},
                      {"schistosity_deg", a.grasselli->schistosity / kDeg},
                      {"criterion", "Grasselli & Egger 2003 with theta*max/(C+1): tau = sigma_n "
                                    "tan(phi_r + theta^(1.18 cos alpha)) (1 + exp(-theta "
                                    "sigma_n / (9 A0 sigma_t))), theta in degrees"}});
  }
  json points = json::array();
  for (const EnvelopePoint& p : a.points)
    points.push_back(
        {{"normal_stress_pa", p.normal_stress_pa}, {"shear_stress_pa", p.shear_stress_pa}});
  json ensembles = json::array();
  for (const StressGroup& g : a.groups) {
    json names = json::array();
    for (size_t i : g.runs) names.push_back(a.runs[i].name);
    auto stats = [](const Stats& st) { return json{{"mean", st.mean}, {"sd", st.sd}}; };
    ensembles.push_back({{"normal_stress_pa", g.normal_stress_pa},
                         {"normal_stiffness_pa_per_m", g.normal_stiffness_pa_per_m},
                         {"runs", names},
                         {"envelope_normal_stress_pa", stats(g.envelope_normal_stress_pa)},
                         {"peak_shear_stress_pa", stats(g.peak_shear_stress_pa)},
                         {"peak_shear_displacement_m", stats(g.peak_shear_displacement_m)},
                         {"residual_shear_stress_pa", stats(g.residual_shear_stress_pa)},
                         {"peak_dilation_angle_deg", stats(g.peak_dilation_angle_deg)}});
  }
  json figs = json::array();
  for (const Figure& f : figures)
    figs.push_back({{"kind", f.kind},
                    {"file", f.file},
                    {"caption", f.caption},
                    {"run", f.run.empty() ? json() : json(f.run)}});
  const PostOptions& o = a.options;
  return {{"options",
           {{"jcs_pa", o.jcs_pa ? json(*o.jcs_pa) : json()},
            {"basic_friction_deg", o.basic_friction ? json(*o.basic_friction / kDeg) : json()},
            {"tensile_strength_pa", o.tensile_pa ? json(*o.tensile_pa) : json()},
            {"schistosity_deg", o.schistosity / kDeg},
            {"surface_report", o.surface_report.empty() ? json() : json(o.surface_report.string())},
            {"material", o.material.empty() ? json() : json(o.material.string())}}},
          {"runs", runs},
          {"ensembles", ensembles},
          {"envelope_points", points},
          {"fits", fits},
          {"surface", surface},
          {"barton_from_z2", predicted},
          {"grasselli", grasselli},
          {"notes", a.notes},
          {"figures", figs}};
}

std::string summary_csv(const Analysis& a) {
  std::ostringstream out;
  out << "run,normal_stress_pa,envelope_normal_stress_pa,normal_stiffness_pa_per_m,peak_shear_"
         "stress_pa,"
         "peak_shear_displacement_m,residual_shear_stress_pa,peak_dilation_angle_deg,"
         "cracks_tension,cracks_shear,cracks_on_joint,cracks_off_joint,"
         "mohr_coulomb_shear_stress_pa,patton_shear_stress_pa,barton_shear_stress_pa,"
         "barton_z2_shear_stress_pa,grasselli_shear_stress_pa,peak_contact_area_ratio,run_dir\n";
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const RunSummary& s = a.runs[i].summary;
    const double sn = a.run_points[i].normal_stress_pa;
    out << csv_field(a.runs[i].name) << ',' << exact(s.normal_stress_pa) << ',' << exact(sn) << ','
        << exact(s.normal_stiffness_pa_per_m) << ',' << exact(s.peak_shear_stress_pa) << ','
        << exact(s.peak_shear_displacement_m) << ',' << exact(s.residual_shear_stress_pa) << ','
        << exact(s.peak_dilation_angle_deg) << ',' << s.cracks.tension << ',' << s.cracks.shear
        << ',' << s.cracks.on_joint << ',' << s.cracks.off_joint << ','
        << exact(a.mohr_coulomb.shear_stress(sn)) << ',' << exact(a.patton.shear_stress(sn)) << ','
        << (a.barton ? exact(a.barton->shear_stress(sn)) : "") << ','
        << (a.barton_z2 ? exact(a.barton_z2->shear_stress(sn)) : "") << ','
        << (a.grasselli ? exact(a.grasselli->shear_stress(sn)) : "") << ','
        << exact(s.peak_contact_area_ratio) << ',' << csv_field(a.runs[i].dir.string()) << '\n';
  }
  return out.str();
}

std::string strength_csv(const Analysis& a) {
  std::ostringstream out;
  out << "normal_stress_pa,normal_stiffness_pa_per_m,runs,envelope_normal_stress_pa,"
         "envelope_normal_stress_sd_pa,peak_shear_stress_pa,peak_shear_stress_sd_pa,"
         "peak_shear_displacement_m,peak_shear_displacement_sd_m,residual_shear_stress_pa,"
         "residual_shear_stress_sd_pa,peak_dilation_angle_deg,peak_dilation_angle_sd_deg,"
         "barton_z2_shear_stress_pa,barton_z2_error,grasselli_shear_stress_pa,grasselli_error\n";
  for (size_t k = 0; k < a.groups.size(); ++k) {
    const StressGroup& g = a.groups[k];
    auto pair = [&](const Stats& st) { return exact(st.mean) + ',' + exact(st.sd); };
    auto predicted = [&](const auto& p) {
      return p ? exact(p->shear_stress_pa[k]) + ',' + exact(p->errors[k]) : std::string(",");
    };
    out << exact(g.normal_stress_pa) << ',' << exact(g.normal_stiffness_pa_per_m) << ','
        << g.runs.size() << ',' << pair(g.envelope_normal_stress_pa) << ','
        << pair(g.peak_shear_stress_pa) << ',' << pair(g.peak_shear_displacement_m) << ','
        << pair(g.residual_shear_stress_pa) << ',' << pair(g.peak_dilation_angle_deg) << ','
        << predicted(a.barton_z2) << ',' << predicted(a.grasselli) << '\n';
  }
  return out.str();
}

std::string fits_csv(const Analysis& a) {
  std::ostringstream out;
  out << "model,cohesion_pa,friction_angle_deg,basic_friction_deg,asperity_angle_deg,jrc,jcs_pa,"
         "rms_pa,points,note\n";
  const std::string n = std::to_string(a.points.size());
  out << "mohr_coulomb," << exact(a.mohr_coulomb.cohesion_pa) << ','
      << exact(a.mohr_coulomb.friction_angle / kDeg) << ",,,,," << exact(a.mohr_coulomb.rms_pa)
      << ',' << n << ",\n";
  const PattonFit& p = a.patton;
  out << "patton,0," << exact(p.total_angle / kDeg) << ','
      << (p.basic_friction ? exact(*p.basic_friction / kDeg) : "") << ','
      << (p.asperity_angle ? exact(*p.asperity_angle / kDeg) : "") << ",,," << exact(p.rms_pa)
      << ',' << n << ",friction_angle_deg is phi_b + i\n";
  if (a.barton)
    out << "barton,,," << exact(a.barton->basic_friction / kDeg) << ",," << exact(a.barton->jrc)
        << ',' << exact(a.barton->jcs_pa) << ',' << exact(a.barton->rms_pa) << ',' << n << ",\n";
  else
    out << "barton,,,,,,,,0," << csv_field("skipped: needs JCS and the basic friction angle")
        << '\n';
  if (a.barton_z2)
    out << "barton_z2,,," << exact(a.barton->basic_friction / kDeg) << ",,"
        << exact(a.barton_z2->jrc) << ',' << exact(a.barton->jcs_pa) << ','
        << exact(a.barton_z2->rms_pa) << ',' << n << ","
        << csv_field("JRC from Z2 = " + exact(a.surface->z2) + " (Tse & Cruden), not fitted")
        << '\n';
  if (a.grasselli)
    out << "grasselli,,," << exact(a.grasselli->residual_friction / kDeg) << ",,,,"
        << exact(a.grasselli->rms_pa) << ',' << n << ','
        << csv_field("theta*max/(C+1) = " + exact(a.grasselli->roughness.parameter() / kDeg) +
                     " deg, A0 = " + exact(a.grasselli->roughness.a0) +
                     ", sigma_t = " + exact(a.grasselli->tensile_pa) + " Pa; not fitted")
        << '\n';
  return out.str();
}

namespace {

constexpr double mpa = 1e6;

// The fitted envelopes: one row per model, with its parameters and RMS residual.
void html_fits_table(std::ostream& h, const Analysis& a) {
  h << "<table id=\"fits\">\n<tr><th>model</th><th>parameters</th><th>RMS residual (MPa)</th>"
       "<th>points</th></tr>\n";
  const MohrCoulombFit& mc = a.mohr_coulomb;
  h << "<tr data-model=\"mohr_coulomb\"><td>Mohr-Coulomb: &tau; = c + &sigma;<sub>n</sub> tan "
       "&phi;</td><td>c = "
    << value_span("mohr_coulomb.cohesion_mpa", mc.cohesion_pa / mpa, 4) << " MPa, &phi; = "
    << value_span("mohr_coulomb.friction_angle_deg", mc.friction_angle / kDeg, 2)
    << "&deg;</td><td>" << value_span("mohr_coulomb.rms_mpa", mc.rms_pa / mpa, 4) << "</td><td>"
    << a.points.size() << "</td></tr>\n";
  const PattonFit& pt = a.patton;
  h << "<tr data-model=\"patton\"><td>Patton: &tau; = &sigma;<sub>n</sub> tan(&phi;<sub>b</sub> "
       "+ i)</td><td>&phi;<sub>b</sub> + i = "
    << value_span("patton.total_angle_deg", pt.total_angle / kDeg, 2) << "&deg;";
  if (pt.asperity_angle)
    h << ", with &phi;<sub>b</sub> = "
      << value_span("patton.basic_friction_deg", *pt.basic_friction / kDeg, 2)
      << "&deg;: i = " << value_span("patton.asperity_angle_deg", *pt.asperity_angle / kDeg, 2)
      << "&deg;";
  h << "</td><td>" << value_span("patton.rms_mpa", pt.rms_pa / mpa, 4) << "</td><td>"
    << a.points.size() << "</td></tr>\n";
  if (a.barton)
    h << "<tr data-model=\"barton\"><td>Barton: &tau; = &sigma;<sub>n</sub> tan(&phi;<sub>b</sub>"
         " + JRC log<sub>10</sub>(JCS/&sigma;<sub>n</sub>))</td><td>JRC = "
      << value_span("barton.jrc", a.barton->jrc, 2)
      << " (JCS = " << value_span("barton.jcs_mpa", a.barton->jcs_pa / mpa, 1)
      << " MPa, &phi;<sub>b</sub> = "
      << value_span("barton.basic_friction_deg", a.barton->basic_friction / kDeg, 1)
      << "&deg;)</td><td>" << value_span("barton.rms_mpa", a.barton->rms_pa / mpa, 4) << "</td><td>"
      << a.points.size() << "</td></tr>\n";
  else
    h << "<tr data-model=\"barton\"><td>Barton</td><td colspan=\"3\">skipped: needs JCS and "
         "the basic friction angle</td></tr>\n";
  if (a.barton_z2)
    h << "<tr data-model=\"barton_z2\"><td>Barton with JRC from Z2 (predicted, not fitted)</td>"
         "<td>JRC = "
      << value_span("barton_z2.jrc", a.barton_z2->jrc, 2) << "</td><td>"
      << value_span("barton_z2.rms_mpa", a.barton_z2->rms_pa / mpa, 4) << "</td><td>"
      << a.points.size() << "</td></tr>\n";
  if (a.grasselli)
    h << "<tr data-model=\"grasselli\"><td>Grasselli: &tau; = &sigma;<sub>n</sub> "
         "tan(&phi;<sub>r</sub> + &theta;<sup>1.18 cos &alpha;</sup>) (1 + exp(&minus;&theta; "
         "&sigma;<sub>n</sub> / (9 A<sub>0</sub> &sigma;<sub>t</sub>))), &theta; = "
         "&theta;*<sub>max</sub>/(C+1) (predicted, not fitted)</td><td>&theta; = "
      << value_span("grasselli.theta_deg", a.grasselli->roughness.parameter() / kDeg, 3)
      << "&deg;, A<sub>0</sub> = " << value_span("grasselli.a0", a.grasselli->roughness.a0, 3)
      << ", &sigma;<sub>t</sub> = "
      << value_span("grasselli.tensile_mpa", a.grasselli->tensile_pa / mpa, 2)
      << " MPa, &phi;<sub>r</sub> = "
      << value_span("grasselli.residual_friction_deg", a.grasselli->residual_friction / kDeg, 1)
      << "&deg;</td><td>" << value_span("grasselli.rms_mpa", a.grasselli->rms_pa / mpa, 4)
      << "</td><td>" << a.points.size() << "</td></tr>\n";
  h << "</table>\n";
}

// One row per normal stress: the measured peak (mean ± sd over the seeds) beside each
// criterion's prediction and its error.
void html_strength_table(std::ostream& h, const Analysis& a) {
  h << "<h2>Measured and predicted peaks</h2>\n<table id=\"strength\">\n<tr>"
       "<th>&sigma;<sub>n</sub> (MPa)</th><th>runs</th><th>&sigma;<sub>n</sub> at peak (MPa)</th>"
       "<th>&tau;<sub>peak</sub> (MPa)</th><th>Barton from Z2 (MPa)</th><th>error</th>"
       "<th>Grasselli (MPa)</th><th>error</th><th>&delta;<sub>s</sub> at peak (mm)</th>"
       "<th>&tau;<sub>residual</sub> (MPa)</th><th>peak dilation angle (&deg;)</th></tr>\n";
  for (size_t i = 0; i < a.groups.size(); ++i) {
    const StressGroup& g = a.groups[i];
    const std::string k = "strength." + std::to_string(i) + ".";
    auto spread = [&](const std::string& key, const Stats& st, double scale, int decimals) {
      std::string cell = value_span(k + key, st.mean * scale, decimals);
      if (g.runs.size() > 1)
        cell += " &plusmn; " + value_span(k + key + "_sd", st.sd * scale, decimals);
      return cell;
    };
    auto predicted = [&](const auto& p, const std::string& key) {
      if (!p) return std::string("<td>-</td><td>-</td>");
      return "<td>" + value_span(k + key + "_mpa", p->shear_stress_pa[i] / mpa, 3) + "</td><td>" +
             value_span(k + key + "_error_percent", 100 * p->errors[i], 1) + "%</td>";
    };
    h << "<tr><td>" << value_span(k + "normal_stress_mpa", g.normal_stress_pa / mpa, 3)
      << "</td><td>" << g.runs.size() << "</td><td>"
      << spread("envelope_normal_stress_mpa", g.envelope_normal_stress_pa, 1 / mpa, 3)
      << "</td><td>" << spread("peak_shear_stress_mpa", g.peak_shear_stress_pa, 1 / mpa, 3)
      << "</td>" << predicted(a.barton_z2, "barton_z2") << predicted(a.grasselli, "grasselli")
      << "<td>" << spread("peak_shear_displacement_mm", g.peak_shear_displacement_m, 1e3, 3)
      << "</td><td>" << spread("residual_shear_stress_mpa", g.residual_shear_stress_pa, 1 / mpa, 3)
      << "</td><td>" << spread("peak_dilation_angle_deg", g.peak_dilation_angle_deg, 1, 2)
      << "</td></tr>\n";
  }
  h << "</table>\n<p>Errors are (measured &minus; predicted) / predicted; with several runs at a "
       "normal stress, the measured values are their mean &plusmn; the sample standard "
       "deviation.</p>\n";
}

// One row per run: its stresses, the models' strengths at its normal stress, its cracks.
void html_runs_table(std::ostream& h, const Analysis& a) {
  const MohrCoulombFit& mc = a.mohr_coulomb;
  const PattonFit& pt = a.patton;
  h << "<h2>Runs</h2>\n<table id=\"runs\">\n<tr><th>run</th><th>&sigma;<sub>n</sub> (MPa)</th>"
       "<th>&sigma;<sub>n</sub> at peak (MPa)</th><th>&tau;<sub>peak</sub> "
       "(MPa)</th><th>&delta;<sub>s</sub> at peak (mm)</th>"
       "<th>&tau;<sub>residual</sub> (MPa)</th><th>peak dilation angle (&deg;)</th>"
       "<th>Mohr-Coulomb (MPa)</th><th>Patton (MPa)</th><th>Barton fit (MPa)</th>"
       "<th>Barton from Z2 (MPa)</th><th>Grasselli (MPa)</th><th>contact-area ratio at "
       "peak</th><th>tension cracks</th>"
       "<th>shear cracks</th>"
       "<th>cracks on joint</th><th>cracks off joint</th></tr>\n";
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const RunSummary& s = a.runs[i].summary;
    const double sn = a.run_points[i].normal_stress_pa;
    const std::string k = "runs." + std::to_string(i) + ".";
    h << "<tr data-run=\"" << escape(a.runs[i].name) << "\"><td>" << escape(a.runs[i].name)
      << "</td><td>" << value_span(k + "normal_stress_mpa", s.normal_stress_pa / mpa, 3)
      << "</td><td>" << value_span(k + "envelope_normal_stress_mpa", sn / mpa, 3) << "</td><td>"
      << value_span(k + "peak_shear_stress_mpa", s.peak_shear_stress_pa / mpa, 3) << "</td><td>"
      << value_span(k + "peak_shear_displacement_mm", s.peak_shear_displacement_m * 1e3, 3)
      << "</td><td>"
      << value_span(k + "residual_shear_stress_mpa", s.residual_shear_stress_pa / mpa, 3)
      << "</td><td>" << value_span(k + "peak_dilation_angle_deg", s.peak_dilation_angle_deg, 2)
      << "</td><td>" << fixed(mc.shear_stress(sn) / mpa, 3) << "</td><td>"
      << fixed(pt.shear_stress(sn) / mpa, 3) << "</td><td>"
      << (a.barton ? fixed(a.barton->shear_stress(sn) / mpa, 3) : "-") << "</td><td>"
      << (a.barton_z2 ? fixed(a.barton_z2->shear_stress(sn) / mpa, 3) : "-") << "</td><td>"
      << (a.grasselli ? fixed(a.grasselli->shear_stress(sn) / mpa, 3) : "-") << "</td><td>"
      << (std::isfinite(s.peak_contact_area_ratio)
              ? value_span(k + "peak_contact_area_ratio", s.peak_contact_area_ratio, 3)
              : std::string("-"))
      << "</td><td>" << value_span(k + "cracks_tension", double(s.cracks.tension), 0) << "</td><td>"
      << value_span(k + "cracks_shear", double(s.cracks.shear), 0) << "</td><td>"
      << value_span(k + "cracks_on_joint", double(s.cracks.on_joint), 0) << "</td><td>"
      << value_span(k + "cracks_off_joint", double(s.cracks.off_joint), 0) << "</td></tr>\n";
  }
  h << "</table>\n";
}

} // namespace

std::string report_html(const Analysis& a, const std::vector<Figure>& figures) {
  std::ostringstream h;
  auto figure = [&](const Figure& f) {
    h << "<figure data-kind=\"" << escape(f.kind) << "\"><img src=\"" << escape(f.file)
      << "\" alt=\"" << escape(f.caption) << "\"><figcaption>" << escape(f.caption)
      << "</figcaption></figure>\n";
  };
  auto figures_of = [&](const std::string& kind) {
    for (const Figure& f : figures)
      if (f.kind == kind) figure(f);
  };
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<title>rockjoint direct shear report</title>\n<style>\n"
       "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}\n"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
       "text-align:right}th{background:#eee}td:first-child{text-align:left}\n"
       "img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0}\n"
       ".damage{display:flex;flex-wrap:wrap;gap:1em}.damage figure{width:48%}\n"
       "</style>\n</head>\n<body>\n<h1>Direct shear report</h1>\n";
  h << "<p>" << a.runs.size() << " runs, normal stress "
    << fixed(a.runs.front().summary.normal_stress_pa / mpa, 3) << " to "
    << fixed(a.runs.back().summary.normal_stress_pa / mpa, 3)
    << " MPa. Envelope points are at the normal stress at the peak where the run records it."
       "</p>\n";

  h << "<h2>Strength envelope</h2>\n";
  figures_of("envelope");
  html_fits_table(h, a);
  if (a.surface) {
    h << "<p id=\"surface\">Surface (" << escape(a.surface->file.string()) << "): Z2 along the "
      << "shear = " << value_span("surface.z2", a.surface->z2, 4) << " at "
      << value_span("surface.sampling_interval_mm", a.surface->sampling_interval_m * 1e3, 3)
      << " mm sampling; JRC = 32.2 + 32.47 log<sub>10</sub> Z2 (Tse &amp; Cruden 1979) = "
      << value_span("surface.jrc_from_z2", a.surface->jrc, 2) << ".";
    if (const auto& d = a.surface->directional)
      h << " Along the shear, A<sub>0</sub> = " << value_span("surface.a0", d->a0, 3)
        << ", &theta;*<sub>max</sub> = "
        << value_span("surface.theta_max_deg", d->theta_max / kDeg, 2)
        << "&deg;, C = " << value_span("surface.c", d->c, 3) << ": &theta;*<sub>max</sub>/(C+1) = "
        << value_span("surface.theta_over_c_plus_1_deg", d->parameter() / kDeg, 3) << "&deg;.";
    h << "</p>\n";
  }
  if (!a.notes.empty()) {
    h << "<ul id=\"notes\">\n";
    for (const std::string& n : a.notes) h << "<li>" << escape(n) << "</li>\n";
    h << "</ul>\n";
  }

  html_strength_table(h, a);
  html_runs_table(h, a);

  h << "<h2>Shear, dilation and crack curves</h2>\n";
  figures_of("shear_curves");
  figures_of("dilation_curves");
  figures_of("crack_curves");
  figures_of("contact_curves");

  bool any_scale = false;
  for (const Figure& f : figures) any_scale = any_scale || f.kind.rfind("scale_", 0) == 0;
  if (any_scale) {
    h << "<h2>Scale</h2>\n<p>The same test on joints of several lengths (boxes of several sizes "
         "along the shear), one line per normal stress. Bandis et al. (1981) found the peak "
         "strength falling and the peak displacement growing with the joint's size.</p>\n";
    figures_of("scale_strength");
    figures_of("scale_displacement");
  }

  bool any_damage = false;
  for (const Figure& f : figures) any_damage = any_damage || f.kind == "damage";
  if (any_damage) {
    h << "<h2>Damage at the end of each test</h2>\n<div class=\"damage\">\n";
    figures_of("damage");
    h << "</div>\n";
  }
  bool any_wall = false;
  for (const Figure& f : figures) any_wall = any_wall || f.kind == "wall_damage";
  if (any_wall) {
    h << "<h2>Damage on each wall at the peak, after it and at the end</h2>\n<p>Each wall's "
         "own surface, its cracks where their bonds were before the shear (the upper wall's "
         "do not move with the block), one colour range per wall and run.</p>\n"
         "<div class=\"damage\">\n";
    figures_of("wall_damage");
    h << "</div>\n";
  }
  h << "</body>\n</html>\n";
  return h.str();
}

void write_report(const fs::path& dir, const Analysis& a, const std::vector<Figure>& figures) {
  write_file_atomic(dir / "summary.json", summary_json(a, figures).dump(2) + "\n");
  write_file_atomic(dir / "summary.csv", summary_csv(a));
  write_file_atomic(dir / "strength.csv", strength_csv(a));
  write_file_atomic(dir / "fits.csv", fits_csv(a));
  // Last: the page refers to everything else.
  write_file_atomic(dir / "report.html", report_html(a, figures));
}

} // namespace rj::post
