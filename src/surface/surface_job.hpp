#pragma once
// rj-import's library entry point: obtain a joint surface (scanned file or synthetic),
// condition it, measure its roughness, write it and its JSON report.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "surface/condition.hpp"
#include "surface/coverage.hpp"
#include "surface/directional.hpp"
#include "surface/mesh.hpp"
#include "surface/overhang.hpp"
#include "surface/roughness.hpp"
#include "surface/synthetic.hpp"
#include "surface/topology.hpp"

namespace rj {

struct SurfaceMetrics {
  size_t triangles = 0, vertices = 0;
  double area_m2 = 0;
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  double sampling_interval_m = 0;
  ProfileRoughness profiles;
  JrcEstimate jrc_x, jrc_y;
  double hurst = 0; // spectral estimate (hurst_exponent_psd); NaN on small or holed fields
  std::vector<DirectionalRoughness> directional;
};

// Measures a conditioned surface (mean plane z = 0, shear along +x): Z2, JRC and Rq from a
// regular resampling at `sampling` metres, Tatone–Grasselli parameters every `azimuth_step`
// radians.
SurfaceMetrics measure_surface(const TriangleMesh& mesh, double sampling, double azimuth_step);

struct SurfaceJob {
  std::filesystem::path input;            // a mesh file, or empty with `synthetic`
  std::optional<SyntheticSpec> synthetic; // generated in the conditioned frame, not levelled
  std::optional<double> scale;            // metres per file unit; unset: millimetres, warned
  double shear_azimuth = 0;               // radians from the file's +x, about the mean normal
  std::optional<std::pair<double, double>> crop; // length (x) and width (y), metres
  bool crop_max = false;    // crop to the largest rectangle the surface covers, re-centred
  double sampling = 0.5e-3; // metres
  double azimuth_step = 0.2617993877991494; // 15°
  double max_overhang_fraction = 0.01;
  std::filesystem::path output; // format from the extension; empty: not written
  std::filesystem::path report; // JSON; empty: not written
};

struct SurfaceResult {
  TriangleMesh mesh;        // conditioned, metres
  RigidTransform transform; // file coordinates × scale → conditioned coordinates
  double scale = 1;
  MeshDefects defects;
  Overhang overhang;
  SurfaceMetrics metrics;
  // The largest axis-aligned rectangle (x along the shear) the output surface covers, and the
  // coverage grid's cell it was found on.
  PlanRectangle covered;
  double coverage_cell = 0;
  std::optional<PlanRectangle> crop; // the rectangle cut, in the levelled frame before any shift
  nlohmann::json report;             // what the --report file holds
};

using Warn = std::function<void(const std::string&)>;

// Runs the whole job. Every check happens before anything is written: on bad input it throws
// (std::runtime_error or std::invalid_argument, one line naming the problem) and leaves no
// output. Warnings (units assumed, implausible extent, repaired defects, overhangs resolved)
// go to `warn`.
SurfaceResult run_surface_job(const SurfaceJob& job, const Warn& warn);

// The report as JSON (keys listed in docs/surfaces.md).
nlohmann::json surface_report(const SurfaceJob& job, const SurfaceResult& result);

} // namespace rj
