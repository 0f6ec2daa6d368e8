#include "render/state_scene.hpp"

#include <cmath>
#include <stdexcept>

namespace rj::render {

namespace {

std::vector<double> as_doubles(const vtk::DataArray& a) {
  return std::visit(
      [](const auto& v) {
        std::vector<double> out(v.begin(), v.end());
        return out;
      },
      a.values);
}

const vtk::DataArray& point_array_sized(const vtk::PolyData& state, const std::string& name) {
  const vtk::DataArray* a = state.find_point_array(name);
  if (!a) {
    std::string known;
    for (const auto& p : state.point_data) known += (known.empty() ? "" : ", ") + p.name;
    throw std::runtime_error("no point array '" + name + "' in the state (it has: " +
                             (known.empty() ? std::string("none") : known) + ")");
  }
  if (a->components < 1 || a->tuples() != state.point_count() ||
      a->size() != a->tuples() * static_cast<size_t>(a->components))
    throw std::runtime_error("point array '" + name + "' has " + std::to_string(a->tuples()) +
                             " tuples for " + std::to_string(state.point_count()) + " points");
  return *a;
}

} // namespace

std::vector<double> scalar_values(const vtk::DataArray& array) {
  std::vector<double> all = as_doubles(array);
  const size_t c = static_cast<size_t>(array.components);
  if (c == 1) return all;
  std::vector<double> out(array.tuples());
  for (size_t i = 0; i < out.size(); ++i) {
    double s = 0.0;
    for (size_t k = 0; k < c; ++k) s += all[i * c + k] * all[i * c + k];
    out[i] = std::sqrt(s);
  }
  return out;
}

Scene particle_scene(const vtk::PolyData& state, const ParticleColouring& colouring) {
  const size_t n = state.point_count();
  if (n == 0) throw std::runtime_error("the state has no particles (no points)");
  const vtk::DataArray& radius_array = point_array_sized(state, "radius_m");
  if (radius_array.components != 1)
    throw std::runtime_error("point array 'radius_m' must have one component");
  const std::vector<double> radii = as_doubles(radius_array);

  Spheres spheres;
  spheres.centres.resize(n);
  spheres.radii = radii;
  for (size_t i = 0; i < n; ++i) {
    spheres.centres[i] = {state.points[3 * i], state.points[3 * i + 1], state.points[3 * i + 2]};
    if (!(radii[i] > 0.0) || !std::isfinite(radii[i]))
      throw std::runtime_error("particle " + std::to_string(i) + " has radius_m " +
                               std::to_string(radii[i]) + " (must be positive)");
  }

  Scene scene;
  if (colouring.by == "side") {
    const std::vector<double> side = scalar_values(point_array_sized(state, "side"));
    spheres.colours.resize(n);
    bool below = false, above = false, neither = false;
    for (double v : side) (v < 0 ? below : v > 0 ? above : neither) = true;
    if (below) scene.legend.push_back({"below joint", categorical(0)});
    if (above) scene.legend.push_back({"above joint", categorical(1)});
    if (neither) scene.legend.push_back({"no side", Colormap::nan_colour()});
    for (size_t i = 0; i < n; ++i)
      spheres.colours[i] = side[i] < 0   ? categorical(0)
                           : side[i] > 0 ? categorical(1)
                                         : Colormap::nan_colour();
  } else {
    const vtk::DataArray& a = point_array_sized(state, colouring.by);
    const std::vector<double> values = scalar_values(a);
    auto [lo, hi] = colouring.range ? *colouring.range : finite_range(values);
    if (colouring.range && !(hi > lo)) throw std::runtime_error("colour range must have min < max");
    ColourBar bar;
    bar.title = a.components == 1 ? a.name : "|" + a.name + "|";
    bar.min = lo;
    bar.max = hi;
    spheres.colours = map_values(values, bar.map, lo, hi);
    scene.colour_bar = bar;
  }
  scene.spheres.push_back(std::move(spheres));
  scene.scale_bar = true;
  return scene;
}

} // namespace rj::render
