#include "post/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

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

} // namespace

SurfaceRoughness read_surface_report(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw std::runtime_error(file.string() + ": no such file");
  json j;
  try {
    j = json::parse(read_file(file));
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  auto number = [&](const char* key) {
    const auto it = j.find(key);
    if (!j.is_object() || it == j.end())
      throw std::runtime_error(file.string() + ": missing key '" + key +
                               "' (is it a surface roughness report from rj-import?)");
    if (!it->is_number() || !std::isfinite(it->get<double>()))
      throw std::runtime_error(file.string() + ": '" + key + "' is not a finite number");
    return it->get<double>();
  };
  SurfaceRoughness s;
  s.file = file;
  s.z2 = number("z2_x");
  s.sampling_interval_m = number("sampling_interval_m");
  if (s.z2 < 0) throw std::runtime_error(file.string() + ": 'z2_x' is negative");
  s.jrc_unclamped = jrc_from_z2(s.z2);
  s.jrc = std::isnan(s.jrc_unclamped) ? 0.0 : std::clamp(s.jrc_unclamped, 0.0, 20.0);
  return s;
}

Analysis analyse(std::vector<Run> runs, const PostOptions& options) {
  Analysis a;
  a.options = options;
  std::stable_sort(runs.begin(), runs.end(), [](const Run& x, const Run& y) {
    return x.summary.normal_stress_pa < y.summary.normal_stress_pa;
  });
  a.runs = std::move(runs);
  for (const Run& r : a.runs)
    a.points.push_back({r.summary.envelope_normal_stress_pa(), r.summary.peak_shear_stress_pa});
  if (a.points.size() < 2)
    throw std::invalid_argument("the envelope needs at least 2 runs (Mohr-Coulomb fits c and "
                                "phi), got " +
                                std::to_string(a.points.size()));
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

  if (!options.surface_report.empty()) {
    a.surface = read_surface_report(options.surface_report);
    if (!(a.surface->z2 > 0)) {
      a.notes.push_back("JRC from Z2: Z2 = 0 (a planar surface); Barton's prediction skipped");
    } else if (a.barton) {
      BartonPrediction p;
      p.jrc = a.surface->jrc;
      for (const EnvelopePoint& pt : a.points) {
        const double t = barton_shear_stress(pt.normal_stress_pa, p.jrc, a.barton->jcs_pa,
                                             a.barton->basic_friction);
        p.shear_stress_pa.push_back(t);
        p.residuals_pa.push_back(pt.shear_stress_pa - t);
      }
      p.rms_pa = rms(p.residuals_pa);
      a.barton_z2 = p;
    } else {
      a.notes.push_back(
          "Barton's strength from Z2 skipped: it needs the JCS and the basic friction angle");
    }
    if (a.surface->z2 > 0 && (a.surface->jrc_unclamped < 0 || a.surface->jrc_unclamped > 20))
      a.notes.push_back("JRC from Z2 = " + exact(a.surface->jrc_unclamped) +
                        " lies outside Barton's 0-20: clamped to " + exact(a.surface->jrc));
  } else {
    a.notes.push_back("no surface roughness report: JRC from Z2 not computed");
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
  json predicted;
  if (a.barton_z2) {
    predicted = {{"jrc", a.barton_z2->jrc},
                 {"shear_stress_pa", a.barton_z2->shear_stress_pa},
                 {"residuals_pa", residuals_json(a.barton_z2->residuals_pa)},
                 {"rms_pa", a.barton_z2->rms_pa}};
  }
  json figs = json::array();
  for (const Figure& f : figures)
    figs.push_back({{"kind", f.kind},
                    {"file", f.file},
                    {"caption", f.caption},
                    {"run", f.run.empty() ? json() : json(f.run)}});
  return {{"options",
           {{"jcs_pa", a.options.jcs_pa ? json(*a.options.jcs_pa) : json()},
            {"basic_friction_deg",
             a.options.basic_friction ? json(*a.options.basic_friction / kDeg) : json()},
            {"surface_report",
             a.options.surface_report.empty() ? json() : json(a.options.surface_report.string())}}},
          {"runs", runs},
          {"fits", fits},
          {"surface", surface},
          {"barton_from_z2", predicted},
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
         "barton_z2_shear_stress_pa,run_dir\n";
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const RunSummary& s = a.runs[i].summary;
    const double sn = a.points[i].normal_stress_pa;
    out << csv_field(a.runs[i].name) << ',' << exact(s.normal_stress_pa) << ',' << exact(sn) << ','
        << exact(s.normal_stiffness_pa_per_m) << ',' << exact(s.peak_shear_stress_pa) << ','
        << exact(s.peak_shear_displacement_m) << ',' << exact(s.residual_shear_stress_pa) << ','
        << exact(s.peak_dilation_angle_deg) << ',' << s.cracks.tension << ',' << s.cracks.shear
        << ',' << s.cracks.on_joint << ',' << s.cracks.off_joint << ','
        << exact(a.mohr_coulomb.shear_stress(sn)) << ',' << exact(a.patton.shear_stress(sn)) << ','
        << (a.barton ? exact(a.barton->shear_stress(sn)) : "") << ','
        << (a.barton_z2 ? exact(a.barton_z2->shear_stress_pa[i]) : "") << ','
        << csv_field(a.runs[i].dir.string()) << '\n';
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
  h << "</table>\n";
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
       "<th>Barton from Z2 (MPa)</th><th>tension cracks</th><th>shear cracks</th>"
       "<th>cracks on joint</th><th>cracks off joint</th></tr>\n";
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const RunSummary& s = a.runs[i].summary;
    const double sn = a.points[i].normal_stress_pa;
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
      << (a.barton_z2 ? fixed(a.barton_z2->shear_stress_pa[i] / mpa, 3) : "-") << "</td><td>"
      << value_span(k + "cracks_tension", double(s.cracks.tension), 0) << "</td><td>"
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
  if (a.surface)
    h << "<p id=\"surface\">Surface (" << escape(a.surface->file.string()) << "): Z2 along the "
      << "shear = " << value_span("surface.z2", a.surface->z2, 4) << " at "
      << value_span("surface.sampling_interval_mm", a.surface->sampling_interval_m * 1e3, 3)
      << " mm sampling; JRC = 32.2 + 32.47 log<sub>10</sub> Z2 (Tse &amp; Cruden 1979) = "
      << value_span("surface.jrc_from_z2", a.surface->jrc, 2) << ".</p>\n";
  if (!a.notes.empty()) {
    h << "<ul id=\"notes\">\n";
    for (const std::string& n : a.notes) h << "<li>" << escape(n) << "</li>\n";
    h << "</ul>\n";
  }

  html_runs_table(h, a);

  h << "<h2>Shear, dilation and crack curves</h2>\n";
  figures_of("shear_curves");
  figures_of("dilation_curves");
  figures_of("crack_curves");

  bool any_damage = false;
  for (const Figure& f : figures) any_damage = any_damage || f.kind == "damage";
  if (any_damage) {
    h << "<h2>Damage at the end of each test</h2>\n<div class=\"damage\">\n";
    figures_of("damage");
    h << "</div>\n";
  }
  h << "</body>\n</html>\n";
  return h.str();
}

void write_report(const fs::path& dir, const Analysis& a, const std::vector<Figure>& figures) {
  write_file_atomic(dir / "summary.json", summary_json(a, figures).dump(2) + "\n");
  write_file_atomic(dir / "summary.csv", summary_csv(a));
  write_file_atomic(dir / "fits.csv", fits_csv(a));
  // Last: the page refers to everything else.
  write_file_atomic(dir / "report.html", report_html(a, figures));
}

} // namespace rj::post
