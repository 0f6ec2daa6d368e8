#include "render/post_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "io/vtk_xml.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/scene_renderer.hpp"

namespace rj::render {

namespace fs = std::filesystem;

namespace {

constexpr double kMPa = 1e6;
constexpr double kMm = 1e-3;
constexpr double kDeg = std::numbers::pi / 180;

std::string number_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A run's colour in every chart: the same run has the same colour in the curves.
Rgb run_colour(size_t i) {
  return categorical(static_cast<int>(i));
}

std::string file_stem(std::string name) {
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return name;
}

} // namespace

std::vector<std::string> run_labels(const post::Analysis& a) {
  std::map<double, int> count;
  for (const post::Run& r : a.runs) ++count[r.summary.normal_stress_pa];
  std::vector<std::string> labels;
  for (const post::Run& r : a.runs) {
    std::string label = number_label(r.summary.normal_stress_pa / kMPa) + " MPa";
    if (count[r.summary.normal_stress_pa] > 1) label += " (" + r.name + ")";
    labels.push_back(label);
  }
  return labels;
}

ChartSpec shear_curves_chart(const post::Analysis& a, const PostFigureOptions& o) {
  ChartSpec spec;
  spec.title = "Shear stress against shear displacement";
  spec.x_title = "shear displacement (mm)";
  spec.y_title = "shear stress (MPa)";
  spec.width = o.chart_width;
  spec.height = o.chart_height;
  const std::vector<std::string> labels = run_labels(a);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    ChartSeries s;
    s.label = labels[i];
    s.colour = run_colour(i);
    for (const post::CurveSample& c : a.runs[i].curve) {
      s.x.push_back(c.shear_displacement_m / kMm);
      s.y.push_back(c.shear_stress_pa / kMPa);
    }
    spec.series.push_back(std::move(s));
  }
  return spec;
}

ChartSpec dilation_curves_chart(const post::Analysis& a, const PostFigureOptions& o) {
  ChartSpec spec;
  spec.title = "Normal displacement (dilation) against shear displacement";
  spec.x_title = "shear displacement (mm)";
  spec.y_title = "normal displacement (mm)";
  spec.legend_corner = ChartSpec::Corner::top_left; // dilation rises to the right
  spec.width = o.chart_width;
  spec.height = o.chart_height;
  const std::vector<std::string> labels = run_labels(a);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    ChartSeries s;
    s.label = labels[i];
    s.colour = run_colour(i);
    for (const post::CurveSample& c : a.runs[i].curve) {
      s.x.push_back(c.shear_displacement_m / kMm);
      s.y.push_back(c.normal_displacement_m / kMm);
    }
    spec.series.push_back(std::move(s));
  }
  return spec;
}

ChartSpec crack_curves_chart(const post::Analysis& a, const PostFigureOptions& o) {
  ChartSpec spec;
  spec.title = "Cracks (broken bonds) against shear displacement";
  spec.x_title = "shear displacement (mm)";
  spec.y_title = "cracks, tension + shear";
  spec.width = o.chart_width;
  spec.height = o.chart_height;
  spec.legend_corner = ChartSpec::Corner::top_left; // counts only grow
  const std::vector<std::string> labels = run_labels(a);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    ChartSeries s;
    s.label = labels[i];
    s.colour = run_colour(i);
    for (const post::CurveSample& c : a.runs[i].curve) {
      s.x.push_back(c.shear_displacement_m / kMm);
      s.y.push_back(c.cracks_tension + c.cracks_shear);
    }
    spec.series.push_back(std::move(s));
  }
  return spec;
}

ChartSpec contact_curves_chart(const post::Analysis& a, const PostFigureOptions& o) {
  ChartSpec spec;
  spec.title = "Contact-area ratio against shear displacement";
  spec.x_title = "shear displacement (mm)";
  spec.y_title = "share of the shared joint surface in contact";
  spec.width = o.chart_width;
  spec.height = o.chart_height;
  spec.y_range = std::make_pair(0.0, 1.05);
  spec.legend_corner = ChartSpec::Corner::bottom_left; // the share falls as the walls part
  const std::vector<std::string> labels = run_labels(a);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    ChartSeries s;
    s.label = labels[i];
    s.colour = run_colour(i);
    for (const post::CurveSample& c : a.runs[i].curve) {
      if (!std::isfinite(c.contact_area_ratio)) continue; // runs from before it was recorded
      s.x.push_back(c.shear_displacement_m / kMm);
      s.y.push_back(c.contact_area_ratio);
    }
    if (!s.x.empty()) spec.series.push_back(std::move(s));
  }
  return spec;
}

ChartSpec scale_chart(const post::Analysis& a, const PostFigureOptions& o, bool displacement) {
  ChartSpec spec;
  spec.title = displacement ? "Peak shear displacement against the joint's length"
                            : "Peak shear strength against the joint's length";
  spec.x_title = "box length along the shear (mm)";
  spec.y_title = displacement ? "shear displacement at the peak (mm)" : "peak shear stress (MPa)";
  spec.width = o.chart_width;
  spec.height = o.chart_height;
  spec.legend_corner = displacement ? ChartSpec::Corner::top_left : ChartSpec::Corner::bottom_left;
  size_t colour = 0;
  for (const post::StressGroup& g : scale_groups(a)) {
    std::vector<std::pair<double, double>> points;
    for (size_t i : g.runs) {
      const post::RunSummary& s = a.runs[i].summary;
      points.emplace_back(s.box_length_m / kMm, displacement ? s.peak_shear_displacement_m / kMm
                                                             : s.peak_shear_stress_pa / kMPa);
    }
    std::sort(points.begin(), points.end());
    ChartSeries line, dots;
    line.label = number_label(g.normal_stress_pa / kMPa) + " MPa";
    line.colour = dots.colour = categorical(static_cast<int>(colour++));
    dots.style = ChartStyle::points;
    // Every run a dot; the line through the mean of the runs (seeds) of each length.
    for (size_t k = 0; k < points.size();) {
      size_t e = k;
      double length = 0, sum = 0;
      while (e < points.size() && post::same_box_length(points[e].first, points[k].first))
        length += points[e].first, sum += points[e].second, dots.x.push_back(points[e].first),
            dots.y.push_back(points[e].second), ++e;
      line.x.push_back(length / static_cast<double>(e - k));
      line.y.push_back(sum / static_cast<double>(e - k));
      k = e;
    }
    spec.series.push_back(std::move(line));
    spec.series.push_back(std::move(dots));
  }
  if (!spec.series.empty()) {
    double lo = INFINITY, hi = 0;
    for (const ChartSeries& s : spec.series)
      for (double y : s.y) lo = std::min(lo, y), hi = std::max(hi, y);
    spec.y_range = std::make_pair(0.0, 1.15 * hi > 0 ? 1.15 * hi : 1.0);
    double xmax = 0;
    for (const ChartSeries& s : spec.series)
      for (double x : s.x) xmax = std::max(xmax, x);
    spec.x_range = std::make_pair(0.0, 1.1 * xmax);
  }
  return spec;
}

std::vector<post::StressGroup> scale_groups(const post::Analysis& a) {
  // The runs of one normal stress and stiffness, when they hold two box lengths or more.
  std::vector<post::StressGroup> out;
  std::vector<post::StressGroup> by_stress;
  auto same = [](double x, double y) {
    return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  };
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const post::RunSummary& s = a.runs[i].summary;
    auto g = std::find_if(by_stress.begin(), by_stress.end(), [&](const post::StressGroup& x) {
      return same(x.normal_stress_pa, s.normal_stress_pa) &&
             same(x.normal_stiffness_pa_per_m, s.normal_stiffness_pa_per_m);
    });
    if (g == by_stress.end()) {
      by_stress.push_back({});
      g = by_stress.end() - 1;
      g->normal_stress_pa = s.normal_stress_pa;
      g->normal_stiffness_pa_per_m = s.normal_stiffness_pa_per_m;
    }
    g->runs.push_back(i);
  }
  for (post::StressGroup g : by_stress) {
    std::vector<double> lengths;
    for (size_t i : g.runs)
      if (a.runs[i].summary.box_length_m > 0) lengths.push_back(a.runs[i].summary.box_length_m);
    std::sort(lengths.begin(), lengths.end());
    const auto distinct =
        std::unique(lengths.begin(), lengths.end(), post::same_box_length) - lengths.begin();
    if (distinct < 2) continue;
    std::erase_if(g.runs, [&](size_t i) { return !(a.runs[i].summary.box_length_m > 0); });
    out.push_back(std::move(g));
  }
  return out;
}

ChartSpec envelope_chart(const post::Analysis& a, const PostFigureOptions& o) {
  ChartSpec spec;
  spec.title = "Peak shear strength envelope";
  spec.x_title = "normal stress (MPa)";
  spec.y_title = "peak shear stress (MPa)";
  spec.legend_corner = ChartSpec::Corner::top_left; // envelopes rise to the right
  spec.width = o.chart_width;
  spec.height = o.chart_height;
  double smax = 0, tmax = 0;
  for (const post::EnvelopePoint& p : a.run_points) {
    smax = std::max(smax, p.normal_stress_pa);
    tmax = std::max(tmax, p.shear_stress_pa);
  }
  for (const post::StressGroup& g : a.groups)
    tmax = std::max(tmax, g.peak_shear_stress_pa.mean + g.peak_shear_stress_pa.sd);
  const double x_hi = 1.1 * smax;
  // Fitted curves may rise faster than the points: the axis shows them up to the last point.
  tmax = std::max({tmax, a.mohr_coulomb.shear_stress(smax), a.patton.shear_stress(smax)});
  if (a.barton) tmax = std::max(tmax, a.barton->shear_stress(smax));
  if (a.barton_z2)
    tmax = std::max(tmax, *std::max_element(a.barton_z2->shear_stress_pa.begin(),
                                            a.barton_z2->shear_stress_pa.end()));
  if (a.grasselli)
    tmax = std::max(tmax, *std::max_element(a.grasselli->shear_stress_pa.begin(),
                                            a.grasselli->shear_stress_pa.end()));
  double y_lo = 0;
  if (a.mohr_coulomb.cohesion_pa < 0) y_lo = 1.1 * a.mohr_coulomb.cohesion_pa;
  spec.x_range = std::make_pair(0.0, x_hi / kMPa);
  spec.y_range = std::make_pair(y_lo / kMPa, std::max(1.15 * tmax, 1e-9) / kMPa);
  const double y_cap = 1.5 * spec.y_range->second * kMPa;

  const int n = 200;
  auto curve = [&](const std::string& label, Rgb colour, ChartStyle style, auto&& tau,
                   double from) {
    ChartSeries s;
    s.label = label;
    s.colour = colour;
    s.style = style;
    for (int k = 0; k <= n; ++k) {
      const double sn = from + (x_hi - from) * k / n;
      const double t = tau(sn);
      if (!std::isfinite(t) || t > y_cap || t < -y_cap) continue;
      s.x.push_back(sn / kMPa);
      s.y.push_back(t / kMPa);
    }
    if (!s.x.empty()) spec.series.push_back(std::move(s));
  };
  const post::MohrCoulombFit& mc = a.mohr_coulomb;
  curve(
      "Mohr-Coulomb: c " + number_label(mc.cohesion_pa / kMPa) + " MPa, phi " +
          number_label(mc.friction_angle / kDeg) + " deg",
      categorical(0), ChartStyle::line, [&](double s) { return mc.shear_stress(s); }, 0.0);
  const post::PattonFit& pt = a.patton;
  std::string patton = "Patton: phi_b + i " + number_label(pt.total_angle / kDeg) + " deg";
  if (pt.asperity_angle) patton += " (i " + number_label(*pt.asperity_angle / kDeg) + " deg)";
  curve(
      patton, categorical(1), ChartStyle::line, [&](double s) { return pt.shear_stress(s); }, 0.0);
  // Barton's angle grows without bound as the normal stress falls: start a little above zero.
  const double start = x_hi / n;
  if (a.barton) {
    const post::BartonFit& b = *a.barton;
    curve(
        "Barton: JRC " + number_label(b.jrc) + " (fitted)", categorical(2), ChartStyle::line,
        [&](double s) {
          const double th = post::barton_angle(s, b.jrc, b.jcs_pa, b.basic_friction);
          return th < std::numbers::pi / 2 && th > -std::numbers::pi / 2 ? b.shear_stress(s) : NAN;
        },
        start);
  }
  if (a.barton_z2 && a.barton) {
    const post::BartonFit& b = *a.barton;
    const double jrc = a.barton_z2->jrc;
    curve(
        "Barton: JRC " + number_label(jrc) + " from Z2", categorical(3), ChartStyle::dashed,
        [&](double s) {
          const double th = post::barton_angle(s, jrc, b.jcs_pa, b.basic_friction);
          return th < std::numbers::pi / 2 && th > -std::numbers::pi / 2
                     ? post::barton_shear_stress(s, jrc, b.jcs_pa, b.basic_friction)
                     : NAN;
        },
        start);
  }
  if (a.grasselli) {
    const post::GrasselliPrediction& g = *a.grasselli;
    curve(
        "Grasselli: theta*max/(C+1) " + number_label(g.roughness.parameter() / kDeg) + " deg",
        categorical(4), ChartStyle::dashed, [&](double s) { return g.shear_stress(s); }, 0.0);
  }
  ChartSeries measured;
  measured.colour = {0, 0, 0};
  measured.style = ChartStyle::points;
  measured.marker_px = 12;
  if (a.ensemble()) {
    // Every seed's peak, small and grey; the means black, with ± one standard deviation.
    ChartSeries seeds;
    seeds.label = "each run";
    seeds.colour = {150, 150, 150};
    seeds.style = ChartStyle::points;
    seeds.marker_px = 7;
    for (const post::EnvelopePoint& p : a.run_points) {
      seeds.x.push_back(p.normal_stress_pa / kMPa);
      seeds.y.push_back(p.shear_stress_pa / kMPa);
    }
    spec.series.push_back(std::move(seeds));
    const double cap = 0.008 * x_hi / kMPa;
    for (const post::StressGroup& g : a.groups) {
      if (g.runs.size() < 2) continue;
      const double x = g.envelope_normal_stress_pa.mean / kMPa;
      const double lo = (g.peak_shear_stress_pa.mean - g.peak_shear_stress_pa.sd) / kMPa;
      const double hi = (g.peak_shear_stress_pa.mean + g.peak_shear_stress_pa.sd) / kMPa;
      for (const auto& [xs, ys] : {std::pair{std::vector{x, x}, std::vector{lo, hi}},
                                   std::pair{std::vector{x - cap, x + cap}, std::vector{lo, lo}},
                                   std::pair{std::vector{x - cap, x + cap}, std::vector{hi, hi}}}) {
        ChartSeries bar;
        bar.colour = {0, 0, 0};
        bar.x = xs;
        bar.y = ys;
        spec.series.push_back(std::move(bar));
      }
    }
    measured.label = "mean peak +- sd";
  } else {
    measured.label = "measured peaks";
  }
  for (const post::EnvelopePoint& p : a.points) {
    measured.x.push_back(p.normal_stress_pa / kMPa);
    measured.y.push_back(p.shear_stress_pa / kMPa);
  }
  spec.series.push_back(std::move(measured));
  return spec;
}

Image damage_map(const fs::path& state_file, const PostFigureOptions& o, std::string& used,
                 const std::function<void(const std::string&)>& warn) {
  const vtk::PolyData state = vtk::read_vtp(state_file);
  std::string errors;
  for (const auto& [by, view] : o.damage_colourings) {
    Scene scene;
    try {
      scene = state_scene(state, {by, std::nullopt});
      if (view == View::section) {
        const auto box = scene.bounds();
        scene = section(scene, section_plane(box));
        scene.frame = box;
        if (!scene.has_geometry()) throw std::runtime_error("the section cuts nothing");
      }
    } catch (const std::exception& e) {
      if (!errors.empty()) errors += "; ";
      errors += by;
      errors += ": ";
      errors += e.what();
      continue;
    }
    if (warn && !errors.empty())
      warn(state_file.string() + ": damage map coloured by '" + by + "' (" + errors + ")");
    scene.background = {255, 255, 255};
    scene.scale_bar = true;
    const Camera camera =
        camera_for(view, scene.bounds(), static_cast<double>(o.map_width) / o.map_height, 0.05,
                   right_strip_reserve(scene));
    used = by + ", " + to_string(view) + " view";
    return render_scene(scene, camera, o.map_width, o.map_height);
  }
  throw std::runtime_error(state_file.string() + ": no colouring can draw it (" + errors + ")");
}

std::vector<WallDamageMoment> wall_damage_moments(const post::Run& run) {
  std::vector<fs::path> frames;
  const fs::path dir = run.dir / "frames";
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("frame_", 0) == 0 && e.path().extension() == ".vtp" &&
          name.find('.') == name.size() - 4) // not a companion (frame_0001.bonds.vtp)
        frames.push_back(e.path());
    }
  std::sort(frames.begin(), frames.end());
  std::vector<WallDamageMoment> out;
  if (run.curve.empty()) return out;
  const double end = run.curve.back().shear_displacement_m;
  if (frames.size() >= 2) {
    // Frame f is written at curve row round(f (rows - 1) / F) (run/shear_run.cpp).
    const double rows = static_cast<double>(run.curve.size()), last = frames.size() - 1.0;
    auto displacement = [&](size_t f) {
      const auto row = static_cast<size_t>(std::lround(static_cast<double>(f) * (rows - 1) / last));
      return run.curve[std::min(row, run.curve.size() - 1)].shear_displacement_m;
    };
    auto nearest = [&](double target) {
      size_t best = 0;
      for (size_t f = 1; f < frames.size(); ++f)
        if (std::abs(displacement(f) - target) < std::abs(displacement(best) - target)) best = f;
      return best;
    };
    const double peak = run.summary.peak_shear_displacement_m;
    const size_t at_peak = nearest(peak), after = nearest(0.5 * (peak + end));
    out.push_back({"at the peak", frames[at_peak], displacement(at_peak)});
    if (after != at_peak && after + 1 < frames.size())
      out.push_back({"after the peak", frames[after], displacement(after)});
  }
  if (!run.final_state.empty()) out.push_back({"at the end", run.final_state, end});
  return out;
}

namespace {

// Each wall's own surface at each moment, on one colour range per wall (the end's, where the
// damage is largest), seen from above. States that are not model states with a joint give
// no map (a warning says so).
void draw_wall_damage(const post::Run& run, size_t index, const std::string& label,
                      const PostFigureOptions& o, std::vector<DrawnFigure>& figures,
                      const std::function<void(const std::string&)>& warn) {
  const std::vector<WallDamageMoment> moments = wall_damage_moments(run);
  if (moments.size() < 2) return; // the end alone is the damage map above
  for (const char* wall : {"lower", "upper"}) {
    StateColouring colouring{std::string(wall) + "-wall-damage", std::nullopt};
    std::vector<Scene> scenes;
    try {
      for (const WallDamageMoment& mo : moments)
        scenes.push_back(state_scene(vtk::read_vtp(mo.state), colouring));
    } catch (const std::exception& e) {
      if (warn) warn(run.name + ": no wall damage maps (" + e.what() + ")");
      return;
    }
    double hi = 0;
    for (const Scene& s : scenes)
      if (s.colour_bar) hi = std::max(hi, s.colour_bar->max);
    for (size_t k = 0; k < moments.size(); ++k) {
      if (hi > 0) {
        colouring.range = std::make_pair(0.0, hi);
        scenes[k] = state_scene(vtk::read_vtp(moments[k].state), colouring);
      }
      Scene& scene = scenes[k];
      scene.background = {255, 255, 255};
      scene.scale_bar = true;
      const Camera camera =
          camera_for(View::top, scene.bounds(), static_cast<double>(o.map_width) / o.map_height,
                     0.05, right_strip_reserve(scene));
      char at[64];
      std::snprintf(at, sizeof at, "%.3g mm", moments[k].shear_displacement_m / kMm);
      std::string moment = moments[k].moment;
      std::replace(moment.begin(), moment.end(), ' ', '_');
      figures.push_back(
          {{"wall_damage",
            "wall_damage_" + std::to_string(index + 1) + "_" + file_stem(run.name) + "_" + wall +
                "_" + moment + ".png",
            std::string(wall == std::string("lower") ? "Lower" : "Upper") + " wall of " + run.name +
                " (" + label + ") " + moments[k].moment + ", " + at + " of shear (peak at " +
                number_label(run.summary.peak_shear_displacement_m / kMm) +
                " mm): cracks per m2 on its own surface",
            run.name},
           render_scene(scene, camera, o.map_width, o.map_height)});
    }
  }
}

} // namespace

std::vector<DrawnFigure> draw_post_figures(const post::Analysis& a, const PostFigureOptions& o,
                                           const std::function<void(const std::string&)>& warn) {
  std::vector<DrawnFigure> figures;
  auto chart = [&](const ChartSpec& spec, const std::string& kind, const std::string& file) {
    figures.push_back({{kind, file, spec.title, ""}, render_chart(spec).image});
  };
  chart(envelope_chart(a, o), "envelope", "envelope.png");
  chart(shear_curves_chart(a, o), "shear_curves", "shear_curves.png");
  chart(dilation_curves_chart(a, o), "dilation_curves", "dilation_curves.png");
  chart(crack_curves_chart(a, o), "crack_curves", "crack_curves.png");
  if (const ChartSpec c = contact_curves_chart(a, o); !c.series.empty())
    chart(c, "contact_curves", "contact_curves.png");
  if (!scale_groups(a).empty()) {
    chart(scale_chart(a, o, false), "scale_strength", "scale_strength.png");
    chart(scale_chart(a, o, true), "scale_displacement", "scale_displacement.png");
  }
  const std::vector<std::string> labels = run_labels(a);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    const post::Run& run = a.runs[i];
    if (run.final_state.empty()) continue;
    std::string used;
    Image image = damage_map(run.final_state, o, used, warn);
    figures.push_back(
        {{"damage", "damage_" + std::to_string(i + 1) + "_" + file_stem(run.name) + ".png",
          "Final state of " + run.name + " (" + labels[i] + "), coloured by " + used, run.name},
         std::move(image)});
  }
  for (size_t i = 0; i < a.runs.size(); ++i)
    draw_wall_damage(a.runs[i], i, labels[i], o, figures, warn);
  return figures;
}

std::vector<post::Figure> write_figures(const fs::path& dir,
                                        const std::vector<DrawnFigure>& figures) {
  std::vector<post::Figure> list;
  for (const DrawnFigure& f : figures) {
    write_png(dir / f.figure.file, f.image);
    list.push_back(f.figure);
  }
  return list;
}

} // namespace rj::render
