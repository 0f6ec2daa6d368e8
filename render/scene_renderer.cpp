#include "render/scene_renderer.hpp"

#include "render/annotations.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

namespace rj::render {

struct SceneRenderer::Props {
  std::vector<vtkSmartPointer<vtkProp>> geometry;
  // Built per frame (the scale bar depends on the camera); removed before the next frame.
  std::vector<vtkSmartPointer<vtkProp>> overlays;
  Rgb background;
  bool scale_bar = false;
  bool has_colour_bar = false;
  ColourBar colour_bar;
  std::vector<LegendEntry> legend;
  bool set = false; // a scene was set (it may have only a frame and annotations)
};

namespace {

vtkSmartPointer<vtkPoints> make_points(const std::vector<Vec3>& p) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(p.size()));
  for (size_t i = 0; i < p.size(); ++i) pts->SetPoint(static_cast<vtkIdType>(i), p[i].data());
  return pts;
}

// Cells from VTK-style end offsets and connectivity, without one InsertNextCell per cell.
vtkSmartPointer<vtkCellArray> make_cells(const std::vector<int64_t>& ends,
                                         const std::vector<int64_t>& connectivity) {
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(ends.size() + 1));
  offsets->SetValue(0, 0);
  for (size_t i = 0; i < ends.size(); ++i)
    offsets->SetValue(static_cast<vtkIdType>(i + 1), static_cast<vtkIdType>(ends[i]));
  conn->SetNumberOfValues(static_cast<vtkIdType>(connectivity.size()));
  for (size_t i = 0; i < connectivity.size(); ++i)
    conn->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(connectivity[i]));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  return cells;
}

vtkSmartPointer<vtkUnsignedCharArray> make_colours(const std::vector<Rgb>& colours, size_t n) {
  auto arr = vtkSmartPointer<vtkUnsignedCharArray>::New();
  arr->SetName("colour");
  arr->SetNumberOfComponents(3);
  arr->SetNumberOfTuples(static_cast<vtkIdType>(n));
  auto* p = arr->GetPointer(0);
  for (size_t i = 0; i < n; ++i) {
    const Rgb& c = colours.size() == 1 ? colours[0] : colours[i];
    p[3 * i] = c.r;
    p[3 * i + 1] = c.g;
    p[3 * i + 2] = c.b;
  }
  return arr;
}

// Ambient and diffuse add up to one, so a surface facing the headlight shows its colour
// exactly (what the colour bar promises) while silhouettes stay visible on black.
void shade(vtkProperty* p, bool lit) {
  p->SetAmbient(0.25);
  p->SetDiffuse(0.75);
  p->SetSpecular(0.0);
  p->SetLighting(lit);
}

void direct_colours(vtkMapper* mapper, bool per_cell) {
  mapper->ScalarVisibilityOn();
  mapper->SetColorModeToDirectScalars();
  if (per_cell)
    mapper->SetScalarModeToUseCellData();
  else
    mapper->SetScalarModeToUsePointData();
}

void add_clip(vtkMapper* mapper, const std::optional<Plane>& clip) {
  if (!clip) return;
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(clip->origin.data());
  plane->SetNormal(clip->normal.data());
  mapper->AddClippingPlane(plane);
}

vtkSmartPointer<vtkProp> sphere_actor(const Spheres& s) {
  const size_t n = s.centres.size();
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(make_points(s.centres));
  std::vector<int64_t> ends(n), ids(n);
  for (size_t i = 0; i < n; ++i) {
    ends[i] = static_cast<int64_t>(i + 1);
    ids[i] = static_cast<int64_t>(i);
  }
  // The impostor mapper draws vertex cells only.
  pd->SetVerts(make_cells(ends, ids));
  // Must be float: vtkOpenGLSphereMapper silently ignores a double scale array.
  vtkNew<vtkFloatArray> radius;
  radius->SetName("radius");
  radius->SetNumberOfValues(static_cast<vtkIdType>(n));
  for (size_t i = 0; i < n; ++i)
    radius->SetValue(static_cast<vtkIdType>(i), static_cast<float>(s.radii[i]));
  pd->GetPointData()->AddArray(radius);
  pd->GetPointData()->SetScalars(make_colours(s.colours, n));

  vtkNew<vtkOpenGLSphereMapper> mapper;
  mapper->SetInputData(pd);
  mapper->SetScaleArray("radius");
  direct_colours(mapper, false);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  shade(actor->GetProperty(), s.lit);
  return actor;
}

vtkSmartPointer<vtkProp> polygon_actor(const std::vector<Vec3>& points,
                                       const std::vector<int64_t>& ends,
                                       const std::vector<int64_t>& connectivity,
                                       const std::vector<Rgb>& colours, bool lit, double opacity,
                                       const std::optional<Plane>& clip) {
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(make_points(points));
  pd->SetPolys(make_cells(ends, connectivity));
  pd->GetCellData()->SetScalars(make_colours(colours, ends.size()));
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(pd);
  direct_colours(mapper, true);
  add_clip(mapper, clip);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  shade(actor->GetProperty(), lit);
  actor->GetProperty()->SetOpacity(opacity);
  return actor;
}

vtkSmartPointer<vtkProp> disc_actor(const Discs& d, const std::optional<Plane>& clip) {
  std::vector<Vec3> points;
  std::vector<int64_t> ends, conn;
  std::vector<Rgb> colours;
  const int m = d.segments;
  const bool solid = d.thickness > 0.0;
  points.reserve(d.centres.size() * m * (solid ? 2 : 1));
  auto polygon = [&](std::initializer_list<int64_t> ids, Rgb colour) {
    conn.insert(conn.end(), ids);
    ends.push_back(static_cast<int64_t>(conn.size()));
    colours.push_back(colour);
  };
  for (size_t i = 0; i < d.centres.size(); ++i) {
    const Vec3& n0 = d.normals[i];
    const double len = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
    const Vec3 n{n0[0] / len, n0[1] / len, n0[2] / len};
    // Any vector not parallel to n gives the disc's in-plane basis u, v.
    const Vec3 a = std::abs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 u{n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]};
    const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& c : u) c /= ul;
    const Vec3 v{n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]};
    const double r = d.radii[i];
    const Rgb colour = d.colours.size() == 1 ? d.colours[0] : d.colours[i];
    // A flat disc is one face; a cylinder has two caps and m side quads.
    const int faces = solid ? 2 : 1;
    const double h = solid ? 0.5 * d.thickness * r : 0.0;
    const int64_t first = static_cast<int64_t>(points.size());
    for (int f = 0; f < faces; ++f) {
      const double off = f == 0 ? h : -h;
      const Vec3 c{d.centres[i][0] + off * n[0], d.centres[i][1] + off * n[1],
                   d.centres[i][2] + off * n[2]};
      for (int k = 0; k < m; ++k) {
        const double t = 2.0 * M_PI * k / m;
        const double cu = r * std::cos(t), sv = r * std::sin(t);
        points.push_back({c[0] + cu * u[0] + sv * v[0], c[1] + cu * u[1] + sv * v[1],
                          c[2] + cu * u[2] + sv * v[2]});
      }
    }
    for (int f = 0; f < faces; ++f) {
      for (int k = 0; k < m; ++k) conn.push_back(first + f * m + k);
      ends.push_back(static_cast<int64_t>(conn.size()));
      colours.push_back(colour);
    }
    if (solid)
      for (int k = 0; k < m; ++k) {
        const int64_t k1 = (k + 1) % m;
        polygon({first + k, first + k1, first + m + k1, first + m + k}, colour);
      }
  }
  return polygon_actor(points, ends, conn, colours, true, 1.0, clip);
}

vtkSmartPointer<vtkProp> line_actor(const Lines& l, const std::optional<Plane>& clip) {
  std::vector<int64_t> ends, conn;
  ends.reserve(l.segments.size());
  conn.reserve(2 * l.segments.size());
  for (const auto& s : l.segments) {
    conn.push_back(s[0]);
    conn.push_back(s[1]);
    ends.push_back(static_cast<int64_t>(conn.size()));
  }
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(make_points(l.points));
  pd->SetLines(make_cells(ends, conn));
  pd->GetCellData()->SetScalars(make_colours(l.colours, l.segments.size()));
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(pd);
  direct_colours(mapper, true);
  add_clip(mapper, clip);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  // Shading a line by a normal it does not have only darkens it at random.
  actor->GetProperty()->LightingOff();
  actor->GetProperty()->SetLineWidth(static_cast<float>(l.width_px));
  return actor;
}

} // namespace

SceneRenderer::SceneRenderer(int width, int height)
    : window_(width, height), props_(std::make_unique<Props>()) {}

SceneRenderer::~SceneRenderer() {
  // The props hold buffers in this window's context; drop them while it is current.
  window_.make_current();
  window_.renderer()->RemoveAllViewProps();
  props_.reset();
}

void SceneRenderer::set_scene(const Scene& scene) {
  scene.validate();
  const std::array<double, 6> b = scene.bounds();
  window_.make_current();
  window_.renderer()->RemoveAllViewProps();
  auto next = std::make_unique<Props>();
  for (const Spheres& s : scene.spheres)
    if (!s.centres.empty()) next->geometry.push_back(sphere_actor(s));
  for (const Discs& d : scene.discs)
    if (!d.centres.empty())
      next->geometry.push_back(
          disc_actor(d, d.section_slab > 0.0 ? std::optional<Plane>() : scene.clip));
  for (const Mesh& m : scene.meshes)
    if (m.polygon_count() > 0)
      next->geometry.push_back(polygon_actor(m.points, m.offsets, m.connectivity, m.colours, m.lit,
                                             m.opacity, scene.clip));
  for (const Lines& l : scene.lines)
    if (!l.segments.empty()) next->geometry.push_back(line_actor(l, scene.clip));
  next->background = scene.background;
  next->scale_bar = scene.scale_bar;
  next->legend = scene.legend;
  if (scene.colour_bar) {
    next->has_colour_bar = true;
    next->colour_bar = *scene.colour_bar;
  }
  for (const auto& p : next->geometry) window_.renderer()->AddViewProp(p);
  next->set = true;
  props_ = std::move(next);
  bounds_ = b;
}

Image SceneRenderer::render(const Camera& camera) {
  if (!props_->set) throw std::logic_error("SceneRenderer::render: no scene set");
  window_.make_current();
  vtkRenderer* ren = window_.renderer();
  // Only the overlays are replaced: removing a prop releases its GPU buffers, and the
  // geometry's should survive from frame to frame.
  for (const auto& p : props_->overlays) ren->RemoveViewProp(p);
  props_->overlays.clear();
  auto overlay = [&](vtkSmartPointer<vtkProp> p) {
    ren->AddViewProp(p);
    props_->overlays.push_back(std::move(p));
  };
  const Rgb bg = props_->background;
  ren->SetBackground(bg.r / 255.0, bg.g / 255.0, bg.b / 255.0);
  const Rgb text = text_colour_on(bg);
  // The legend sits at the top of the right-hand strip, the colour bar below it.
  constexpr double strip_top = 0.95;
  double bar_top = strip_top;
  if (!props_->legend.empty()) {
    overlay(make_legend(props_->legend, text, width(), height(), strip_top));
    bar_top -= legend_height_fraction(props_->legend.size(), height());
  }
  if (props_->has_colour_bar) overlay(make_colour_bar(props_->colour_bar, text, height(), bar_top));
  if (props_->scale_bar && camera.parallel)
    overlay(make_scale_bar(pixels_per_metre(camera, height()), width(), height(), text));

  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(camera.position.data());
  cam->SetFocalPoint(camera.focal_point.data());
  cam->SetViewUp(camera.view_up.data());
  cam->SetParallelProjection(camera.parallel);
  cam->SetParallelScale(camera.parallel_scale);
  cam->SetViewAngle(camera.view_angle_deg);
  // Depth range from the scene's own bounds: VTK's automatic reset does not know the sphere
  // impostors' radii.
  const double* dir = cam->GetDirectionOfProjection();
  double near = HUGE_VAL, far = -HUGE_VAL;
  for (int i = 0; i < 8; ++i) {
    const double c[3] = {bounds_[i & 1 ? 1 : 0], bounds_[i & 2 ? 3 : 2], bounds_[i & 4 ? 5 : 4]};
    const double d = (c[0] - camera.position[0]) * dir[0] + (c[1] - camera.position[1]) * dir[1] +
                     (c[2] - camera.position[2]) * dir[2];
    near = std::min(near, d);
    far = std::max(far, d);
  }
  const double pad = 0.05 * (far - near) + 1e-9;
  far += pad;
  near = std::max(near - pad, far * 1e-4);
  cam->SetClippingRange(near, far);
  return window_.capture();
}

double right_strip_reserve(const Scene& scene) {
  return scene.colour_bar || !scene.legend.empty() ? kColourBarReserve : 0.0;
}

Image render_scene(const Scene& scene, const Camera& camera, int width, int height) {
  SceneRenderer r(width, height);
  return r.render(scene, camera);
}

} // namespace rj::render
