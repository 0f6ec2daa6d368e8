#pragma once
// Turns a Scene into VTK props in an off-screen window and draws it from a Camera. One
// SceneRenderer keeps its window and GPU buffers between frames: set a scene once and render it
// from several cameras, or set a new scene for every frame of a sequence.
#include <array>
#include <memory>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/offscreen_window.hpp"
#include "render/scene.hpp"

namespace rj::render {

class SceneRenderer {
public:
  SceneRenderer(int width, int height);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const { return window_.width(); }
  int height() const { return window_.height(); }

  // Replaces what is drawn. Throws std::invalid_argument (see Scene::validate) and
  // std::runtime_error for an empty scene.
  void set_scene(const Scene& scene);
  // Draws the current scene; throws std::logic_error if there is none.
  Image render(const Camera& camera);
  Image render(const Scene& scene, const Camera& camera) {
    set_scene(scene);
    return render(camera);
  }
  // Bounds of the current scene, as Scene::bounds.
  const std::array<double, 6>& bounds() const { return bounds_; }

private:
  struct Props;
  OffscreenWindow window_;
  std::unique_ptr<Props> props_;
  std::array<double, 6> bounds_{};
};

// The fraction of the image width to keep free of the model for the colour bar and legend
// (pass it to camera_for): kColourBarReserve when the scene has either, else 0.
double right_strip_reserve(const Scene& scene);

// One image in a window made for it.
Image render_scene(const Scene& scene, const Camera& camera, int width, int height);

} // namespace rj::render
