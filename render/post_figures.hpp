#pragma once
// The figures of an rj-post report: shear stress and dilation against shear displacement (one
// line per run), the strength envelope with the fitted curves, and a damage map of each run's
// final state. Charts are drawn by chart.hpp, damage maps by state_scene + SceneRenderer (what
// rj-render draws).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "post/report.hpp"
#include "render/camera.hpp"
#include "render/chart.hpp"
#include "render/state_scene.hpp"

namespace rj::render {

struct PostFigureOptions {
  int chart_width = 1000, chart_height = 650; // pixels
  int map_width = 900, map_height = 600;      // pixels
  // Colourings (state_scene's, as rj-render --color) tried in order for the damage map, each
  // with its view; the first the render library can draw from the file is used (the errors of
  // those before it are reported through warn). A model state with a joint gives the joint
  // surface by cracks per m2 seen from above; one without, particles by broken bonds in the
  // section through the box.
  std::vector<std::pair<std::string, View>> damage_colourings = {{"joint-damage", View::top},
                                                                 {"damage", View::section},
                                                                 {"cracks", View::iso},
                                                                 {"side", View::front},
                                                                 {"none", View::iso}};
};

// The chart specifications, in display units (mm, MPa), without drawing them.
ChartSpec shear_curves_chart(const post::Analysis& analysis, const PostFigureOptions& options);
ChartSpec dilation_curves_chart(const post::Analysis& analysis, const PostFigureOptions& options);
// The contact-area ratio of each run against shear displacement (runs that recorded it).
ChartSpec contact_curves_chart(const post::Analysis& a, const PostFigureOptions& o);
ChartSpec crack_curves_chart(const post::Analysis& analysis, const PostFigureOptions& options);
ChartSpec envelope_chart(const post::Analysis& analysis, const PostFigureOptions& options);
// A scale series: the runs of each normal stress that hold two box lengths or more, and the
// chart of their peak strength (or peak displacement) against the box's length.
std::vector<post::StressGroup> scale_groups(const post::Analysis& analysis);
ChartSpec scale_chart(const post::Analysis& analysis, const PostFigureOptions& options,
                      bool displacement);

// The legend label of each run: its normal stress ("5 MPa"), with the run's name when two runs
// share a normal stress.
std::vector<std::string> run_labels(const post::Analysis& analysis);

// Draws the damage map of a final state file with the first colouring that works; returns the
// image and sets used to the colouring's name and view ("joint-damage, top view"). Throws
// std::runtime_error naming the file when it cannot be read or none of the colourings can draw it.
Image damage_map(const std::filesystem::path& state, const PostFigureOptions& options,
                 std::string& used, const std::function<void(const std::string&)>& warn = {});

// The states a run's wall damage maps are drawn from: the frame nearest the peak, the one
// nearest halfway from the peak to the end (when it is another), and final.vtp.
struct WallDamageMoment {
  std::string moment; // "at the peak", "after the peak", "at the end"
  std::filesystem::path state;
  double shear_displacement_m = 0;
};
std::vector<WallDamageMoment> wall_damage_moments(const post::Run& run);

struct DrawnFigure {
  post::Figure figure;
  Image image;
};

// Draws every figure in memory (nothing is written, so bad input fails before any output):
// the envelope, the curve charts (shear stress, dilation, cracks), and a damage map for each run
// with a final state. Throws std::runtime_error naming the file when a final state cannot be read
// or drawn.
std::vector<DrawnFigure> draw_post_figures(const post::Analysis& analysis,
                                           const PostFigureOptions& options,
                                           const std::function<void(const std::string&)>& warn);

// Writes the PNGs into dir (which must exist), each atomically, and lists them for the report.
std::vector<post::Figure> write_figures(const std::filesystem::path& dir,
                                        const std::vector<DrawnFigure>& figures);

} // namespace rj::render
