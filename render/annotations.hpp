#pragma once
// The 2D overlays: a colour bar for the mapped quantity and a scale bar of round length.
#include <string>
#include <vector>

#include <vtkProp.h>
#include <vtkSmartPointer.h>

#include "render/scene.hpp"

namespace rj::render {

// The largest 1, 2 or 5 times a power of ten not above max_length (> 0).
double round_scale_length(double max_length);

// A length in metres written with a unit that keeps the number between 1 and 1000
// ("5 mm", "200 µm", "1.5 m").
std::string format_length(double metres);

// Text that stands out on this background: white on dark, black on light.
Rgb text_colour_on(Rgb background);

// A vertical colour bar along the right edge, titled, with tick labels, its title reaching
// up to top_fraction of the image height.
vtkSmartPointer<vtkProp> make_colour_bar(const ColourBar& bar, Rgb text, int image_height,
                                         double top_fraction = 0.92);

// Fraction of the image height a legend of n entries takes.
double legend_height_fraction(size_t n, int image_height);

// Coloured squares with their labels, top-down in the right-hand strip, starting at
// top_fraction of the image height from the bottom.
vtkSmartPointer<vtkProp> make_legend(const std::vector<LegendEntry>& entries, Rgb text,
                                     int image_width, int image_height, double top_fraction);

// A bar in the lower left corner covering at most a fifth of the image width, labelled with
// its length; pixels_per_metre comes from the parallel camera.
vtkSmartPointer<vtkProp> make_scale_bar(double pixels_per_metre, int image_width, int image_height,
                                        Rgb colour);

} // namespace rj::render
