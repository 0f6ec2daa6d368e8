#include "render/chart.hpp"

#include "render/offscreen_window.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

namespace rj::render {

namespace {

// DejaVu Sans (Debian's fonts-dejavu-core) when installed, VTK's built-in Arial otherwise; the
// charts' texts are plain ASCII, so either draws them.
const char* kFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

void set_font(vtkTextProperty* text, int size, bool bold = false) {
  text->SetFontSize(size);
  text->SetColor(0, 0, 0);
  text->SetBold(bold);
  std::error_code ec;
  if (std::filesystem::is_regular_file(kFontFile, ec)) {
    text->SetFontFamily(VTK_FONT_FILE);
    text->SetFontFile(kFontFile);
  }
}

void check(const ChartSpec& spec) {
  if (spec.width < 64 || spec.height < 64 || spec.width > 8192 || spec.height > 8192)
    throw std::invalid_argument("chart size " + std::to_string(spec.width) + "x" +
                                std::to_string(spec.height) + " is outside 64..8192 pixels");
  size_t points = 0;
  for (const ChartSeries& s : spec.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("chart series '" + s.label + "': " + std::to_string(s.x.size()) +
                                  " x values but " + std::to_string(s.y.size()) + " y values");
    for (size_t i = 0; i < s.x.size(); ++i)
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        throw std::invalid_argument("chart series '" + s.label + "': point " + std::to_string(i) +
                                    " is not finite");
    points += s.x.size();
  }
  if (points == 0) throw std::invalid_argument("chart '" + spec.title + "' has no points");
  for (const auto* r : {&spec.x_range, &spec.y_range})
    if (*r &&
        !((*r)->second > (*r)->first && std::isfinite((*r)->first) && std::isfinite((*r)->second)))
      throw std::invalid_argument("chart '" + spec.title + "': empty or non-finite axis range");
}

void style_axis(vtkAxis* axis, const std::string& title,
                const std::optional<std::pair<double, double>>& range) {
  axis->SetTitle(title);
  set_font(axis->GetTitleProperties(), 20, true);
  set_font(axis->GetLabelProperties(), 17);
  axis->GetPen()->SetColor(0, 0, 0, 255);
  axis->GetGridPen()->SetColor(215, 215, 215, 255);
  if (range) {
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(range->first, range->second);
  }
}

} // namespace

std::pair<double, double> ChartImage::to_pixel(double x, double y) const {
  const double px = plot_left + (x - x_min) / (x_max - x_min) * (plot_right - plot_left);
  const double py = plot_bottom - (y - y_min) / (y_max - y_min) * (plot_bottom - plot_top);
  return {px, py};
}

ChartImage render_chart(const ChartSpec& spec) {
  check(spec);
  OffscreenWindow window(spec.width, spec.height);
  window.renderer()->SetBackground(1, 1, 1);

  vtkNew<vtkChartXY> chart;
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(chart);
  window.renderer()->AddActor(actor);

  chart->SetTitle(spec.title);
  set_font(chart->GetTitleProperties(), 22, true);
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), spec.x_title, spec.x_range);
  style_axis(chart->GetAxis(vtkAxis::LEFT), spec.y_title, spec.y_range);

  bool any_label = false;
  for (const ChartSeries& s : spec.series) {
    if (s.x.empty()) continue;
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("x");
    ys->SetName(s.label.empty() ? "y" : s.label.c_str());
    xs->SetNumberOfValues(static_cast<vtkIdType>(s.x.size()));
    ys->SetNumberOfValues(static_cast<vtkIdType>(s.y.size()));
    for (size_t i = 0; i < s.x.size(); ++i) {
      xs->SetValue(static_cast<vtkIdType>(i), s.x[i]);
      ys->SetValue(static_cast<vtkIdType>(i), s.y[i]);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    vtkPlot* plot =
        chart->AddPlot(s.style == ChartStyle::points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.colour.r, s.colour.g, s.colour.b, 255);
    plot->SetWidth(static_cast<float>(s.width_px));
    plot->SetLabel(s.label);
    plot->SetLegendVisibility(!s.label.empty());
    any_label = any_label || !s.label.empty();
    if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
      if (s.style == ChartStyle::points) {
        points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        points->SetMarkerSize(static_cast<float>(s.marker_px));
      } else {
        points->SetMarkerStyle(vtkPlotPoints::NONE);
      }
    }
    if (s.style == ChartStyle::dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
  }
  chart->SetShowLegend(spec.legend && any_label);
  if (spec.legend && any_label) {
    vtkChartLegend* legend = chart->GetLegend();
    set_font(legend->GetLabelProperties(), 17);
    legend->SetLabelSize(17);
    legend->GetBrush()->SetColor(255, 255, 255, 230);
    using C = ChartSpec::Corner;
    const bool left = spec.legend_corner == C::top_left || spec.legend_corner == C::bottom_left;
    const bool top = spec.legend_corner == C::top_left || spec.legend_corner == C::top_right;
    legend->SetHorizontalAlignment(left ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
    legend->SetVerticalAlignment(top ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
  }

  ChartImage out;
  out.image = window.capture();
  // The axes know where they were drawn only after a paint (scene units are pixels from the
  // bottom-left corner).
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  const float* b1 = bottom->GetPoint1();
  const float* b2 = bottom->GetPoint2();
  const float* l2 = left->GetPoint2();
  out.plot_left = static_cast<int>(std::lround(b1[0]));
  out.plot_right = static_cast<int>(std::lround(b2[0]));
  out.plot_bottom = spec.height - 1 - static_cast<int>(std::lround(b1[1]));
  out.plot_top = spec.height - 1 - static_cast<int>(std::lround(l2[1]));
  out.x_min = bottom->GetMinimum();
  out.x_max = bottom->GetMaximum();
  out.y_min = left->GetMinimum();
  out.y_max = left->GetMaximum();
  return out;
}

} // namespace rj::render
