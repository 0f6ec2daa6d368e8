#pragma once
// A VTK render window drawing into an OSMesa context that this object creates and owns: no X
// display and no Xvfb. Any number may be created one after another in a process; each one makes
// its context current while it renders.
#include <memory>

#include "render/image.hpp"

class vtkRenderWindow;
class vtkRenderer;

namespace rj::render {

class OffscreenWindow {
public:
  // Throws std::runtime_error when OSMesa cannot give a core-profile 3.2 context or the size is
  // not positive, and when the executable does not export the glX shims (link it against
  // rockjoint_render, which adds -rdynamic).
  OffscreenWindow(int width, int height);
  ~OffscreenWindow();
  OffscreenWindow(const OffscreenWindow&) = delete;
  OffscreenWindow& operator=(const OffscreenWindow&) = delete;

  int width() const;
  int height() const;

  // The single renderer filling the window; add props to it.
  vtkRenderer* renderer();
  vtkRenderWindow* window();

  // Makes this window's context current (VTK calls this itself before drawing; call it before
  // releasing VTK objects that hold GPU resources).
  void make_current();

  // Renders the renderer's props and reads the colour buffer back.
  Image capture();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace rj::render
