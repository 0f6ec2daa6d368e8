#include "render/offscreen_window.hpp"

#include "render/glx_shim.hpp"

#include <GL/osmesa.h>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkWindowToImageFilter.h>

namespace rj::render {

struct OffscreenWindow::Impl {
  int width = 0, height = 0;
  OSMesaContext context = nullptr;
  // OSMesa's default framebuffer; VTK draws into its own framebuffer object and blits here, so
  // the image is read back through VTK, not from this buffer.
  std::vector<unsigned char> buffer;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkSmartPointer<vtkRenderer> renderer;
  vtkNew<vtkCallbackCommand> make_current_cb, is_current_cb, supports_cb, is_direct_cb;

  // Runs before the members are destroyed, so the VTK objects are reset here, in order, while
  // the context still exists.
  ~Impl() {
    if (!context) return;
    // GPU resources belong to this context: release them while it is current, before it goes.
    if (window && OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      if (renderer) {
        renderer->RemoveAllViewProps();
        window->RemoveRenderer(renderer);
      }
      renderer = nullptr;
      window->Finalize();
    }
    renderer = nullptr;
    window = nullptr;
    OSMesaDestroyContext(context);
  }

  void make_current() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }

  static void on_make_current(vtkObject*, unsigned long, void* client, void*) {
    auto* impl = static_cast<Impl*>(client);
    // Called from inside VTK's render loop, where an exception would unwind through VTK; a
    // failure leaves the old context current and shows up as VTK's GL errors instead.
    OSMesaMakeCurrent(impl->context, impl->buffer.data(), GL_UNSIGNED_BYTE, impl->width,
                      impl->height);
  }
  static void on_is_current(vtkObject*, unsigned long, void* client, void* call) {
    *static_cast<bool*>(call) = OSMesaGetCurrentContext() == static_cast<Impl*>(client)->context;
  }
  static void on_yes(vtkObject*, unsigned long, void*, void* call) { *static_cast<int*>(call) = 1; }
};

OffscreenWindow::OffscreenWindow(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw std::runtime_error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is out of range (1..16384 pixels each way)");
  if (!glx_shim_active())
    throw std::runtime_error("glX shims not exported: link the executable against rockjoint_render "
                             "(it needs -rdynamic)");
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  // VTK's OpenGL2 backend needs a 3.2 core context; OSMesa's default is legacy 2.1.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         2,
                         0};
  m.context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!m.context) throw std::runtime_error("OSMesa could not create an OpenGL 3.2 core context");
  m.make_current();

  m.window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  m.make_current_cb->SetCallback(Impl::on_make_current);
  m.make_current_cb->SetClientData(&m);
  m.is_current_cb->SetCallback(Impl::on_is_current);
  m.is_current_cb->SetClientData(&m);
  m.supports_cb->SetCallback(Impl::on_yes);
  m.is_direct_cb->SetCallback(Impl::on_yes);
  m.window->AddObserver(vtkCommand::WindowMakeCurrentEvent, m.make_current_cb);
  m.window->AddObserver(vtkCommand::WindowIsCurrentEvent, m.is_current_cb);
  m.window->AddObserver(vtkCommand::WindowSupportsOpenGLEvent, m.supports_cb);
  m.window->AddObserver(vtkCommand::WindowIsDirectEvent, m.is_direct_cb);
  m.window->SetIsDirect(1);
  m.window->SetSupportsOpenGL(1);
  m.window->SetOwnContext(0);
  m.window->SetReadyForRendering(true);
  m.window->SetOffScreenRendering(1);
  // Multisampling and FXAA would blend colours at edges; tests and colour maps want the exact
  // colours and hard edges.
  m.window->SetMultiSamples(0);
  m.window->SetSize(width, height);
  m.window->SetScreenSize(width, height);
  m.window->SetMapped(1);
  m.renderer = vtkSmartPointer<vtkRenderer>::New();
  m.window->AddRenderer(m.renderer);
  if (!m.window->InitializeFromCurrentContext())
    throw std::runtime_error("VTK could not initialise from the OSMesa context");
}

// Impl's destructor releases VTK's resources in the context and then the context, also when
// the constructor throws half-way.
OffscreenWindow::~OffscreenWindow() = default;

int OffscreenWindow::width() const {
  return impl_->width;
}
int OffscreenWindow::height() const {
  return impl_->height;
}
vtkRenderer* OffscreenWindow::renderer() {
  return impl_->renderer;
}
vtkRenderWindow* OffscreenWindow::window() {
  return impl_->window;
}
void OffscreenWindow::make_current() {
  impl_->make_current();
}

Image OffscreenWindow::capture() {
  impl_->make_current();
  impl_->window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkImageData* data = grab->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  if (dims[0] != impl_->width || dims[1] != impl_->height ||
      data->GetNumberOfScalarComponents() != 3)
    throw std::runtime_error("reading the rendered image back failed");
  Image image(dims[0], dims[1]);
  const auto* src = static_cast<const uint8_t*>(data->GetScalarPointer());
  const size_t row = static_cast<size_t>(dims[0]) * 3;
  for (int y = 0; y < dims[1]; ++y)
    std::memcpy(image.rgb.data() + y * row, src + (dims[1] - 1 - y) * row, row);
  return image;
}

} // namespace rj::render
