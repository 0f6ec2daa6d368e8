#include "surface/surface_job.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "model/parameter_error.hpp"
#include "surface/export.hpp"
#include "surface/height_field.hpp"
#include "surface/import.hpp"
#include "surface/locator.hpp"

namespace rj {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

std::string millimetres(double metres) {
  std::ostringstream s;
  s.precision(4);
  s << metres * 1e3 << " mm";
  return s.str();
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

} // namespace

SurfaceMetrics measure_surface(const TriangleMesh& mesh, double sampling, double azimuth_step) {
  SurfaceMetrics m;
  m.triangles = mesh.triangle_count();
  m.vertices = mesh.vertex_count();
  m.area_m2 = mesh.total_area();
  m.extent_m = mesh.bounds().extent();
  m.sampling_interval_m = sampling;
  const SurfaceLocator where(mesh);
  const HeightField field = resample_height_field(where, sampling);
  m.profiles = profile_roughness(field);
  m.jrc_x = jrc_from_z2(m.profiles.z2_x);
  m.jrc_y = jrc_from_z2(m.profiles.z2_y);
  m.hurst = hurst_exponent_psd(field);
  m.directional = directional_roughness_rose(mesh, azimuth_step);
  return m;
}

SurfaceResult run_surface_job(const SurfaceJob& job, const Warn& warn) {
  SurfaceResult r;
  // Refuse an unknown output extension before any work.
  if (!job.output.empty()) mesh_format_for(job.output);
  if (job.synthetic) {
    r.mesh = make_synthetic_surface(*job.synthetic);
  } else {
    ImportedMesh imported = import_mesh(job.input);
    if (imported.point_cloud_points)
      warn(job.input.string() + ": no faces, triangulated " +
           std::to_string(imported.point_cloud_points) + " points on their mean plane (Delaunay)");
    r.mesh = std::move(imported.mesh);
    if (job.scale) {
      r.scale = *job.scale;
    } else {
      r.scale = 1e-3;
      warn("the file's length unit is not given: assuming the file is in millimetres");
    }
    if (!(r.scale > 0) || !std::isfinite(r.scale))
      throw ParameterError("scale", "the scale (metres per file unit) must be a positive number");
    for (auto& p : r.mesh.vertices) p *= r.scale;
  }
  r.defects = repair_mesh(r.mesh);
  if (r.mesh.triangles.empty())
    throw std::runtime_error(
        (job.synthetic ? std::string("synthetic surface") : job.input.string()) +
        ": no triangle of non-zero area");
  if (r.defects.degenerate_removed)
    warn(std::to_string(r.defects.degenerate_removed) +
         " degenerate (zero-area) triangles removed");
  if (r.defects.duplicate_removed)
    warn(std::to_string(r.defects.duplicate_removed) + " duplicate triangles removed");
  if (r.defects.turned)
    warn(std::to_string(r.defects.turned) +
         " triangles wound against their neighbours, turned over");
  if (r.defects.non_manifold_edges)
    warn(std::to_string(r.defects.non_manifold_edges) +
         " non-manifold edges (shared by more than two triangles)");
  if (r.defects.holes) warn(std::to_string(r.defects.holes) + " holes in the surface");
  if (r.defects.pieces > 1)
    warn("the surface is in " + std::to_string(r.defects.pieces) + " disconnected pieces");

  if (!job.synthetic) {
    const Leveling lv = level_surface(r.mesh, job.shear_azimuth);
    r.transform = lv.transform;
  }
  r.overhang = keep_upper_envelope(r.mesh, job.max_overhang_fraction);
  if (r.overhang.triangles) {
    std::ostringstream s;
    s.precision(3);
    s << "the surface overhangs over " << 100 * r.overhang.fraction << "% of its area: kept the "
      << "upper envelope (" << r.overhang.triangles << " downward-facing and "
      << r.overhang.hidden_removed << " hidden triangles removed)";
    warn(s.str());
  }
  if (job.crop && job.crop_max) throw ParameterError("crop", "give a size or max, not both");
  if (job.crop) {
    r.crop = PlanRectangle{0, 0, job.crop->first, job.crop->second};
    crop_to_rectangle(r.mesh, *r.crop);
  } else if (job.crop_max) {
    // Cut to what the scan really covers, then bring that rectangle's centre to the origin,
    // where rj-specimen puts the specimen's.
    r.crop = largest_covered_rectangle(r.mesh, coverage_cell(r.mesh));
    crop_to_rectangle(r.mesh, *r.crop);
    const Eigen::Vector3d shift(-r.crop->centre_x, -r.crop->centre_y, 0);
    for (Eigen::Vector3d& v : r.mesh.vertices) v += shift;
    r.transform.offset += shift;
  }
  r.coverage_cell = coverage_cell(r.mesh);
  r.covered = largest_covered_rectangle(r.mesh, r.coverage_cell);
  if (job.crop) {
    const PlanRectangle want{0, 0, job.crop->first, job.crop->second};
    if (const auto gap = uncovered_point(r.mesh, want, r.coverage_cell)) {
      std::ostringstream s;
      s.precision(4);
      s << "the crop is not fully covered: no surface at (" << gap->x() * 1e3 << ", "
        << gap->y() * 1e3 << ") mm; the largest rectangle the surface covers is "
        << r.covered.length * 1e3 << " x " << r.covered.width * 1e3 << " mm centred at ("
        << r.covered.centre_x * 1e3 << ", " << r.covered.centre_y * 1e3
        << ") mm (a crop to max cuts to it)";
      warn(s.str());
    }
  }

  const Eigen::Vector3d ext = r.mesh.bounds().extent();
  const double plan = std::max(ext.x(), ext.y());
  if (plan < 5e-3 || plan > 10.0)
    warn("the surface spans " + millimetres(ext.x()) + " x " + millimetres(ext.y()) +
         ", implausible for a joint specimen (expected 5 mm to 10 m): check the file's length "
         "unit");

  r.metrics = measure_surface(r.mesh, job.sampling, job.azimuth_step);
  for (const auto& [axis, jrc] :
       {std::pair{"x", r.metrics.jrc_x}, std::pair{"y", r.metrics.jrc_y}}) {
    if (jrc.in_range) continue;
    std::ostringstream s;
    s.precision(4);
    s << "JRC along " << axis
      << " from Z2 = " << (axis[0] == 'x' ? r.metrics.profiles.z2_x : r.metrics.profiles.z2_y)
      << " lies outside the correlation's range 0-20: clamped to " << jrc.jrc;
    warn(s.str());
  }
  r.report = surface_report(job, r);
  if (!job.output.empty()) write_mesh(r.mesh, job.output);
  if (!job.report.empty()) write_file_atomic(job.report, r.report.dump(2) + "\n");
  return r;
}

nlohmann::json surface_report(const SurfaceJob& job, const SurfaceResult& r) {
  using nlohmann::json;
  const SurfaceMetrics& m = r.metrics;
  json directional = json::array();
  for (const auto& d : m.directional)
    // k·step in radians comes back as 14.999999999999998°: round to a nano-degree.
    directional.push_back({{"azimuth_deg", std::round(d.azimuth / deg * 1e9) / 1e9},
                           {"A0", d.a0},
                           {"theta_max_deg", d.theta_max / deg},
                           {"C", d.c},
                           {"theta_max_over_c_plus_1", d.theta_max_over_c_plus_1 / deg}});
  json rotation = json::array();
  for (int i = 0; i < 3; ++i)
    rotation.push_back(
        {r.transform.rotation(i, 0), r.transform.rotation(i, 1), r.transform.rotation(i, 2)});
  json report = {
      {"source", job.synthetic ? json("synthetic") : json(job.input.string())},
      {"output", job.output.empty() ? json() : json(job.output.string())},
      {"triangles", m.triangles},
      {"vertices", m.vertices},
      {"area_m2", m.area_m2},
      {"extent_m", vec(m.extent_m)},
      {"transform",
       {{"scale", r.scale},
        {"rotation", rotation},
        {"offset", vec(r.transform.offset)},
        {"meaning", "p_conditioned = rotation * (scale * p_file) + offset, metres"}}},
      {"sampling_interval_m", m.sampling_interval_m},
      {"z2_x", m.profiles.z2_x},
      {"z2_y", m.profiles.z2_y},
      {"jrc_x", m.jrc_x.jrc},
      {"jrc_y", m.jrc_y.jrc},
      {"jrc_x_unclamped", finite_or_null(m.jrc_x.unclamped)},
      {"jrc_y_unclamped", finite_or_null(m.jrc_y.unclamped)},
      {"jrc_x_in_range", m.jrc_x.in_range},
      {"jrc_y_in_range", m.jrc_y.in_range},
      {"rq_m", m.profiles.rq_m},
      {"hurst", finite_or_null(m.hurst)},
      {"profiles_x", m.profiles.profiles_x},
      {"profiles_y", m.profiles.profiles_y},
      {"directional", directional},
      {"defects",
       {{"degenerate_removed", r.defects.degenerate_removed},
        {"turned", r.defects.turned},
        {"duplicate_removed", r.defects.duplicate_removed},
        {"non_manifold_edges", r.defects.non_manifold_edges},
        {"holes", r.defects.holes},
        {"pieces", r.defects.pieces}}},
      {"largest_rectangle",
       {{"centre_m", {r.covered.centre_x, r.covered.centre_y}},
        {"size_m", {r.covered.length, r.covered.width}},
        {"cell_m", r.coverage_cell},
        {"meaning", "the largest axis-aligned rectangle (x along the shear) the surface covers, "
                    "in its own coordinates"}}},
      {"crop", r.crop ? json{{"centre_m", {r.crop->centre_x, r.crop->centre_y}},
                             {"size_m", {r.crop->length, r.crop->width}},
                             {"max", job.crop_max}}
                      : json()},
      {"overhang",
       {{"fraction", r.overhang.fraction},
        {"area_m2", r.overhang.area_m2},
        {"triangles_removed", r.overhang.triangles + r.overhang.hidden_removed}}},
  };
  if (job.synthetic) {
    const SyntheticSpec& s = *job.synthetic;
    static const char* kinds[] = {"planar", "sawtooth", "sinusoid", "fractal"};
    json spec = {{"kind", kinds[static_cast<int>(s.kind)]},
                 {"size_m", {s.length, s.width}},
                 {"resolution_m", s.resolution}};
    if (s.kind == SyntheticKind::sawtooth)
      spec.update({{"angle_deg", s.angle / deg},
                   {"wavelength_m", s.wavelength},
                   {"asymmetric", s.asymmetric}});
    if (s.kind == SyntheticKind::sinusoid)
      spec.update({{"amplitude_m", s.amplitude}, {"wavelength_m", s.wavelength}});
    if (s.kind == SyntheticKind::fractal)
      spec.update({{"hurst", s.hurst}, {"rms_m", s.rms}, {"seed", s.seed}});
    report["synthetic"] = spec;
  }
  return report;
}

} // namespace rj
