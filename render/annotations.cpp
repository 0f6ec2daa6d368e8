#include "render/annotations.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkPropAssembly.h>
#include <vtkProperty2D.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

namespace rj::render {

double round_scale_length(double max_length) {
  if (!(max_length > 0.0) || !std::isfinite(max_length))
    throw std::invalid_argument("scale bar: no room for a bar");
  const double decade = std::pow(10.0, std::floor(std::log10(max_length)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= max_length * (1.0 + 1e-12)) return m * decade;
  return decade;
}

std::string format_length(double metres) {
  struct Unit {
    double scale;
    const char* name;
  };
  static constexpr Unit units[] = {{1e3, "km"}, {1.0, "m"}, {1e-3, "mm"}, {1e-6, "\xC2\xB5m"}};
  const double a = std::abs(metres);
  Unit u = units[3];
  for (const Unit& c : units)
    if (a >= c.scale * (1.0 - 1e-9)) {
      u = c;
      break;
    }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g %s", metres / u.scale, u.name);
  return buf;
}

Rgb text_colour_on(Rgb bg) {
  const double luminance = 0.2126 * bg.r + 0.7152 * bg.g + 0.0722 * bg.b;
  return luminance < 128.0 ? Rgb{255, 255, 255} : Rgb{0, 0, 0};
}

namespace {

void style(vtkTextProperty* p, Rgb c, int size) {
  p->SetColor(c.r / 255.0, c.g / 255.0, c.b / 255.0);
  p->SetFontSize(size);
  p->SetFontFamilyToArial();
  p->ShadowOff();
  p->BoldOff();
  p->ItalicOff();
}

int font_size(int image_height) {
  return std::max(12, image_height / 45);
}

} // namespace

double legend_height_fraction(size_t n, int image_height) {
  return n == 0 ? 0.0
                : (1.6 * static_cast<double>(n) + 0.5) * font_size(image_height) / image_height;
}

vtkSmartPointer<vtkProp> make_colour_bar(const ColourBar& bar, Rgb text, int image_height,
                                         double top_fraction) {
  constexpr int n = 256;
  vtkNew<vtkLookupTable> lut;
  lut->SetNumberOfTableValues(n);
  lut->SetRange(bar.min, bar.max > bar.min ? bar.max : bar.min + 1.0);
  for (int i = 0; i < n; ++i) {
    const Rgb c = bar.map.at(static_cast<double>(i) / (n - 1));
    lut->SetTableValue(i, c.r / 255.0, c.g / 255.0, c.b / 255.0, 1.0);
  }
  lut->SetNanColor(Colormap::nan_colour().r / 255.0, Colormap::nan_colour().g / 255.0,
                   Colormap::nan_colour().b / 255.0, 1.0);
  auto actor = vtkSmartPointer<vtkScalarBarActor>::New();
  actor->SetLookupTable(lut);
  actor->SetTitle(bar.title.c_str());
  actor->SetNumberOfLabels(5);
  actor->SetLabelFormat("%-#.3g");
  actor->SetMaximumNumberOfColors(n);
  actor->SetOrientationToVertical();
  actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  actor->GetPositionCoordinate()->SetValue(0.86, 0.08);
  actor->SetWidth(0.12);
  actor->SetHeight(std::max(0.1, top_fraction - 0.12));
  actor->SetBarRatio(0.3);
  actor->SetVerticalTitleSeparation(font_size(image_height) / 2);
  // Without this VTK scales the text with the bar and ignores the font sizes set below.
  actor->UnconstrainedFontSizeOn();
  style(actor->GetTitleTextProperty(), text, font_size(image_height));
  style(actor->GetLabelTextProperty(), text, font_size(image_height) * 4 / 5);
  return actor;
}

namespace {

vtkSmartPointer<vtkActor2D> rectangle(double x0, double y0, double x1, double y1, Rgb colour) {
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(x0, y0, 0);
  pts->InsertNextPoint(x1, y0, 0);
  pts->InsertNextPoint(x1, y1, 0);
  pts->InsertNextPoint(x0, y1, 0);
  vtkNew<vtkCellArray> polys;
  const vtkIdType quad[4] = {0, 1, 2, 3};
  polys->InsertNextCell(4, quad);
  vtkNew<vtkPolyData> shape;
  shape->SetPoints(pts);
  shape->SetPolys(polys);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(shape);
  auto actor = vtkSmartPointer<vtkActor2D>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(colour.r / 255.0, colour.g / 255.0, colour.b / 255.0);
  return actor;
}

} // namespace

vtkSmartPointer<vtkProp> make_legend(const std::vector<LegendEntry>& entries, Rgb text,
                                     int image_width, int image_height, double top_fraction) {
  const int size = font_size(image_height);
  const double x0 = 0.86 * image_width;
  const double step = 1.6 * size;
  auto group = vtkSmartPointer<vtkPropAssembly>::New();
  double y = top_fraction * image_height - size;
  for (const LegendEntry& e : entries) {
    group->AddPart(rectangle(x0, y, x0 + size, y + size, e.colour));
    vtkNew<vtkTextActor> label;
    label->SetInput(e.label.c_str());
    style(label->GetTextProperty(), text, size * 4 / 5);
    label->GetTextProperty()->SetVerticalJustificationToCentered();
    label->SetDisplayPosition(static_cast<int>(x0 + 1.5 * size), static_cast<int>(y + size / 2.0));
    group->AddPart(label);
    y -= step;
  }
  return group;
}

vtkSmartPointer<vtkProp> make_scale_bar(double pixels_per_metre, int image_width, int image_height,
                                        Rgb colour) {
  const double length = round_scale_length(0.2 * image_width / pixels_per_metre);
  const double px = length * pixels_per_metre;
  const double x0 = 0.04 * image_width;
  const double y0 = 0.05 * image_height;
  const double h = std::max(3.0, image_height / 150.0);

  vtkSmartPointer<vtkActor2D> bar_actor = rectangle(x0, y0, x0 + px, y0 + h, colour);

  vtkNew<vtkTextActor> label;
  label->SetInput(format_length(length).c_str());
  style(label->GetTextProperty(), colour, font_size(image_height));
  label->GetTextProperty()->SetJustificationToCentered();
  label->GetTextProperty()->SetVerticalJustificationToBottom();
  label->SetDisplayPosition(static_cast<int>(x0 + px / 2), static_cast<int>(y0 + h + 4));

  auto group = vtkSmartPointer<vtkPropAssembly>::New();
  group->AddPart(bar_actor);
  group->AddPart(label);
  return group;
}

} // namespace rj::render
