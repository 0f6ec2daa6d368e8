#include "surface/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "surface/locator.hpp"

namespace rj {

namespace {

// Nodes spanning [lo, hi] in n equal cells, the two end ones a hair inside, where the
// locator's point-in-triangle tests answer for a surface that ends there.
std::vector<double> nodes(double lo, double hi, size_t n) {
  std::vector<double> x(n + 1);
  const double hair = 1e-9 * (hi - lo);
  for (size_t i = 0; i <= n; ++i) x[i] = lo + (hi - lo) * static_cast<double>(i) / n;
  x.front() += hair;
  x.back() -= hair;
  return x;
}

size_t cells_along(double extent, double cell) {
  const double n = std::ceil(extent / cell - 1e-9);
  if (!(n <= 4096)) throw std::invalid_argument("coverage: more than 4096 cells along a side");
  return std::max<size_t>(1, static_cast<size_t>(n));
}

} // namespace

double coverage_cell(const TriangleMesh& s) {
  const Bounds b = s.bounds();
  const double longer = std::max(b.extent().x(), b.extent().y());
  double plan = 0;
  for (size_t t = 0; t < s.triangle_count(); ++t) plan += std::abs(s.area_vector(t).z());
  const double mean = s.triangle_count() ? std::sqrt(plan / s.triangle_count()) : longer;
  return std::clamp(mean / 2, longer / 2000, longer / 200);
}

PlanRectangle largest_covered_rectangle(const TriangleMesh& surface, double cell) {
  if (!(cell > 0)) throw std::invalid_argument("coverage: the cell must be positive");
  const Bounds b = surface.bounds();
  const size_t nx = cells_along(b.extent().x(), cell), ny = cells_along(b.extent().y(), cell);
  const std::vector<double> xs = nodes(b.min.x(), b.max.x(), nx);
  const std::vector<double> ys = nodes(b.min.y(), b.max.y(), ny);
  const SurfaceLocator locator(surface);
  std::vector<char> node(xs.size() * ys.size());
  for (size_t j = 0; j < ys.size(); ++j)
    for (size_t i = 0; i < xs.size(); ++i)
      node[j * xs.size() + i] = locator.under(xs[i], ys[j]).has_value();
  auto covered = [&](size_t i, size_t j) {
    const size_t w = xs.size();
    return node[j * w + i] && node[j * w + i + 1] && node[(j + 1) * w + i] &&
           node[(j + 1) * w + i + 1];
  };
  // Row by row, the run of covered cells up to this row in each column is a histogram; the
  // largest rectangle under it, over all rows, is the largest covered rectangle.
  std::vector<size_t> height(nx, 0);
  double best = 0;
  size_t bi0 = 0, bi1 = 0, bj0 = 0, bj1 = 0; // cells [bi0, bi1) x [bj0, bj1)
  const double cx = (b.max.x() - b.min.x()) / nx, cy = (b.max.y() - b.min.y()) / ny;
  for (size_t j = 0; j < ny; ++j) {
    for (size_t i = 0; i < nx; ++i) height[i] = covered(i, j) ? height[i] + 1 : 0;
    std::vector<size_t> stack; // columns of increasing height
    for (size_t i = 0; i <= nx; ++i) {
      const size_t h = i < nx ? height[i] : 0;
      while (!stack.empty() && height[stack.back()] >= h) {
        const size_t top = stack.back();
        stack.pop_back();
        const size_t left = stack.empty() ? 0 : stack.back() + 1;
        const double area = (i - left) * cx * height[top] * cy;
        if (area > best * (1 + 1e-12)) {
          best = area;
          bi0 = left, bi1 = i, bj1 = j + 1, bj0 = j + 1 - height[top];
        }
      }
      stack.push_back(i);
    }
  }
  if (!(best > 0)) throw std::invalid_argument("coverage: the surface covers no cell");
  const double x0 = b.min.x() + bi0 * cx, x1 = b.min.x() + bi1 * cx;
  const double y0 = b.min.y() + bj0 * cy, y1 = b.min.y() + bj1 * cy;
  return {0.5 * (x0 + x1), 0.5 * (y0 + y1), x1 - x0, y1 - y0};
}

std::optional<Eigen::Vector2d> uncovered_point(const TriangleMesh& surface, const PlanRectangle& r,
                                               double cell) {
  if (!(cell > 0)) throw std::invalid_argument("coverage: the cell must be positive");
  const SurfaceLocator locator(surface);
  const std::vector<double> xs =
      nodes(r.centre_x - r.length / 2, r.centre_x + r.length / 2, cells_along(r.length, cell));
  const std::vector<double> ys =
      nodes(r.centre_y - r.width / 2, r.centre_y + r.width / 2, cells_along(r.width, cell));
  for (double y : ys)
    for (double x : xs)
      if (!locator.under(x, y)) return Eigen::Vector2d(x, y);
  return std::nullopt;
}

} // namespace rj
