#pragma once
// XY charts (lines and markers, axes with titles, a legend) drawn off-screen by VTK's chart
// classes (vtkChartXY in a vtkContextActor) into the OSMesa window of offscreen_window.hpp.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/image.hpp"

namespace rj::render {

enum class ChartStyle {
  line,   // solid polyline through the points in order
  dashed, // dashed polyline
  points, // markers only (filled circles)
};

struct ChartSeries {
  std::string label; // legend entry; empty: left out of the legend
  std::vector<double> x, y;
  Rgb colour;
  ChartStyle style = ChartStyle::line;
  double width_px = 2.0;   // line width
  double marker_px = 10.0; // marker size for points
};

struct ChartSpec {
  std::string title;
  std::string x_title, y_title; // with the unit, e.g. "shear displacement (mm)"
  std::vector<ChartSeries> series;
  // Axis ranges in data units; absent: VTK's automatic range over the data (rounded out).
  std::optional<std::pair<double, double>> x_range, y_range;
  bool legend = true;
  // The corner of the plot area the legend sits in, where it hides the least.
  enum class Corner {
    top_left,
    top_right,
    bottom_left,
    bottom_right
  } legend_corner = Corner::top_right;
  int width = 1000, height = 650; // pixels
};

struct ChartImage {
  Image image;
  // The plot area (inside the axes) in image pixels, x to the right, y down from the top.
  int plot_left = 0, plot_right = 0, plot_top = 0, plot_bottom = 0;
  // The axis ranges the chart drew with, data units.
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;

  // Image position of a data point (fractional pixels).
  std::pair<double, double> to_pixel(double x, double y) const;
};

// Draws the chart on a white background. Throws std::invalid_argument when a series' x and y
// differ in size or hold a non-finite value, when a given range is empty, when there is no
// series with a point or the size is outside 64..8192 pixels; std::runtime_error when the
// off-screen window cannot be made.
ChartImage render_chart(const ChartSpec& spec);

} // namespace rj::render
