#include "render/state_scene.hpp"

#include <cmath>
#include <stdexcept>

namespace rj::render {

namespace {

// The colour of surfaces and particles when nothing is mapped: light enough to show shading.
constexpr Rgb kPlain{200, 200, 200};

std::vector<double> as_doubles(const vtk::DataArray& a) {
  return std::visit(
      [](const auto& v) {
        std::vector<double> out(v.begin(), v.end());
        return out;
      },
      a.values);
}

std::string names(const std::vector<vtk::DataArray>& arrays) {
  std::string known;
  for (const auto& p : arrays) known += (known.empty() ? "" : ", ") + p.name;
  return known.empty() ? "none" : known;
}

void check_size(const vtk::DataArray& a, size_t tuples, const char* kind, const char* items) {
  if (a.components < 1 || a.tuples() != tuples ||
      a.size() != a.tuples() * static_cast<size_t>(a.components))
    throw std::runtime_error(std::string(kind) + " array '" + a.name + "' has " +
                             std::to_string(a.tuples()) + " tuples for " + std::to_string(tuples) +
                             " " + items);
}

const vtk::DataArray& point_array_sized(const vtk::PolyData& state, const std::string& name) {
  const vtk::DataArray* a = state.find_point_array(name);
  if (!a)
    throw std::runtime_error("no point array '" + name +
                             "' (the file has: " + names(state.point_data) + ")");
  check_size(*a, state.point_count(), "point", "points");
  return *a;
}

// Per-cell values for the cells of one kind (first = index of their first cell in the file's
// cell order: verts, lines, polys): the cell array of that name, else the point array averaged
// over each cell's points.
std::vector<double> cell_values(const vtk::PolyData& state, const vtk::CellArray& cells,
                                size_t first, const std::string& name) {
  const size_t total = state.verts.size() + state.lines.size() + state.polys.size();
  const size_t n = cells.size();
  if (const vtk::DataArray* c = state.find_cell_array(name)) {
    check_size(*c, total, "cell", "cells");
    const std::vector<double> all = scalar_values(*c);
    return {all.begin() + static_cast<std::ptrdiff_t>(first),
            all.begin() + static_cast<std::ptrdiff_t>(first + n)};
  }
  const vtk::DataArray* p = state.find_point_array(name);
  if (!p)
    throw std::runtime_error("no cell or point array '" + name +
                             "' (the file has cell arrays: " + names(state.cell_data) +
                             "; point arrays: " + names(state.point_data) + ")");
  check_size(*p, state.point_count(), "point", "points");
  const std::vector<double> at_points = scalar_values(*p);
  std::vector<double> out(n);
  int64_t begin = 0;
  for (size_t k = 0; k < n; ++k) {
    const int64_t end = cells.offsets[k];
    double sum = 0.0;
    for (int64_t j = begin; j < end; ++j)
      sum += at_points[static_cast<size_t>(cells.connectivity[static_cast<size_t>(j)])];
    out[k] = end > begin ? sum / static_cast<double>(end - begin) : NAN;
    begin = end;
  }
  return out;
}

void check_cells(const vtk::CellArray& cells, size_t points, const char* kind) {
  int64_t begin = 0;
  for (int64_t end : cells.offsets) {
    if (end < begin || end > static_cast<int64_t>(cells.connectivity.size()))
      throw std::runtime_error(std::string(kind) + " offsets do not match their connectivity");
    begin = end;
  }
  for (int64_t id : cells.connectivity)
    if (id < 0 || static_cast<size_t>(id) >= points)
      throw std::runtime_error(std::string(kind) + " point index " + std::to_string(id) +
                               " out of range");
}

Rgb side_colour(double side) {
  return side < 0 ? categorical(0) : side > 0 ? categorical(1) : Colormap::nan_colour();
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

Scene state_scene(const vtk::PolyData& state, const StateColouring& colouring) {
  const size_t n = state.point_count();
  const bool has_particles = n > 0 && state.find_point_array("radius_m") != nullptr;
  const bool has_polygons = state.polys.size() > 0;
  const bool has_lines = state.lines.size() > 0;
  if (!has_particles && !has_polygons && !has_lines)
    throw std::runtime_error("nothing to draw: no particles (points with radius_m), lines or "
                             "polygons (the file has point arrays: " +
                             names(state.point_data) + ")");
  check_cells(state.polys, n, "polygon");
  check_cells(state.lines, n, "line");

  const std::string& by = colouring.by;
  const bool mapped = by != "side" && by != "none";
  auto point = [&](size_t i) -> Vec3 {
    return {state.points[3 * i], state.points[3 * i + 1], state.points[3 * i + 2]};
  };
  // Values first, for every kind, so that one range covers everything drawn.
  std::vector<double> particle_values, mesh_values, line_cell_values;
  Scene scene;

  Spheres spheres;
  if (has_particles) {
    const vtk::DataArray& radius_array = point_array_sized(state, "radius_m");
    if (radius_array.components != 1)
      throw std::runtime_error("point array 'radius_m' must have one component");
    spheres.radii = as_doubles(radius_array);
    spheres.centres.resize(n);
    for (size_t i = 0; i < n; ++i) {
      spheres.centres[i] = point(i);
      if (!(spheres.radii[i] > 0.0) || !std::isfinite(spheres.radii[i]))
        throw std::runtime_error("particle " + std::to_string(i) + " has radius_m " +
                                 std::to_string(spheres.radii[i]) + " (must be positive)");
    }
    if (mapped) particle_values = scalar_values(point_array_sized(state, by));
  }
  Mesh mesh;
  if (has_polygons) {
    mesh.points.resize(n);
    for (size_t i = 0; i < n; ++i) mesh.points[i] = point(i);
    mesh.connectivity = state.polys.connectivity;
    mesh.offsets = state.polys.offsets;
    if (mapped)
      mesh_values = cell_values(state, state.polys, state.verts.size() + state.lines.size(), by);
  }
  // Polylines become their segments; segment k belongs to cell line_cell[k].
  Lines lines;
  std::vector<size_t> line_cell;
  if (has_lines) {
    lines.points.resize(n);
    for (size_t i = 0; i < n; ++i) lines.points[i] = point(i);
    int64_t begin = 0;
    for (size_t c = 0; c < state.lines.size(); ++c) {
      const int64_t end = state.lines.offsets[c];
      for (int64_t j = begin; j + 1 < end; ++j) {
        lines.segments.push_back({state.lines.connectivity[static_cast<size_t>(j)],
                                  state.lines.connectivity[static_cast<size_t>(j + 1)]});
        line_cell.push_back(c);
      }
      begin = end;
    }
    lines.width_px = 2.0;
    if (mapped) line_cell_values = cell_values(state, state.lines, state.verts.size(), by);
  }

  if (mapped) {
    std::pair<double, double> range;
    if (colouring.range) {
      range = *colouring.range;
      if (!(range.second > range.first))
        throw std::runtime_error("colour range must have min < max");
    } else {
      std::vector<double> all = particle_values;
      all.insert(all.end(), mesh_values.begin(), mesh_values.end());
      all.insert(all.end(), line_cell_values.begin(), line_cell_values.end());
      range = finite_range(all);
    }
    const vtk::DataArray* a = state.find_point_array(by);
    if (!a) a = state.find_cell_array(by);
    ColourBar bar;
    bar.title = a && a->components > 1 ? "|" + by + "|" : by;
    bar.min = range.first;
    bar.max = range.second;
    spheres.colours = map_values(particle_values, bar.map, bar.min, bar.max);
    mesh.colours = map_values(mesh_values, bar.map, bar.min, bar.max);
    for (size_t c : line_cell)
      lines.colours.push_back(bar.map.map(line_cell_values[c], bar.min, bar.max));
    scene.colour_bar = bar;
  } else if (by == "none") {
    spheres.colours = {kPlain};
    mesh.colours = {kPlain};
    lines.colours = {kPlain};
  } else {
    const std::vector<double> side = scalar_values(point_array_sized(state, "side"));
    bool below = false, above = false, neither = false;
    auto note = [&](double v) {
      (v < 0 ? below : v > 0 ? above : neither) = true;
      return side_colour(v);
    };
    if (has_particles) {
      spheres.colours.resize(n);
      for (size_t i = 0; i < n; ++i) spheres.colours[i] = note(side[i]);
    }
    // Polygons and segments take their first point's side: sides are labelled per point.
    if (has_polygons) {
      int64_t begin = 0;
      for (int64_t end : mesh.offsets) {
        mesh.colours.push_back(
            note(side[static_cast<size_t>(mesh.connectivity[static_cast<size_t>(begin)])]));
        begin = end;
      }
    }
    for (const auto& seg : lines.segments)
      lines.colours.push_back(note(side[static_cast<size_t>(seg[0])]));
    if (below) scene.legend.push_back({"below joint", categorical(0)});
    if (above) scene.legend.push_back({"above joint", categorical(1)});
    if (neither) scene.legend.push_back({"no side", Colormap::nan_colour()});
  }
  if (has_particles) scene.spheres.push_back(std::move(spheres));
  if (has_polygons) scene.meshes.push_back(std::move(mesh));
  if (!lines.segments.empty()) scene.lines.push_back(std::move(lines));
  scene.scale_bar = true;
  return scene;
}

} // namespace rj::render
