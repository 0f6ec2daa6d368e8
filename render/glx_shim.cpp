#include "render/glx_shim.hpp"

#include <GL/osmesa.h>
#include <cstring>
#include <dlfcn.h>

// The signatures follow <GL/glx.h> with Display* as void* and Bool as int (same ABI); the header
// itself is not included because it would drag in Xlib for types no caller here looks into.
extern "C" {

using RjGlxProc = void (*)();

// GLEW's glxewInit needs a non-null current display before it accepts the context; no code
// looks inside it except the shims below, so any unique address will do.
static char rj_no_display;

__attribute__((visibility("default"))) void* glXGetCurrentDisplay() {
  return &rj_no_display;
}

// GLX 1.4 with no extensions, so that neither GLEW nor VTK takes a GLX-specific path.
__attribute__((visibility("default"))) int glXQueryVersion(void*, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

__attribute__((visibility("default"))) const char* glXGetClientString(void*, int) {
  return "";
}

__attribute__((visibility("default"))) const char* glXQueryExtensionsString(void*, int) {
  return "";
}

__attribute__((visibility("default"))) RjGlxProc glXGetProcAddressARB(const unsigned char* name);

__attribute__((visibility("default"))) RjGlxProc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}

__attribute__((visibility("default"))) RjGlxProc glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  // GLEW fetches some glX functions through this lookup too (glXGetCurrentDisplay first of
  // all); OSMesa knows none of them, so hand out ours and leave the rest unsupported.
  if (std::strncmp(n, "glX", 3) == 0) {
    static const struct {
      const char* name;
      RjGlxProc proc;
    } own[] = {
        {"glXGetCurrentDisplay", reinterpret_cast<RjGlxProc>(&glXGetCurrentDisplay)},
        {"glXQueryVersion", reinterpret_cast<RjGlxProc>(&glXQueryVersion)},
        {"glXGetClientString", reinterpret_cast<RjGlxProc>(&glXGetClientString)},
        {"glXQueryExtensionsString", reinterpret_cast<RjGlxProc>(&glXQueryExtensionsString)},
        {"glXGetProcAddress", reinterpret_cast<RjGlxProc>(&glXGetProcAddress)},
        {"glXGetProcAddressARB", reinterpret_cast<RjGlxProc>(&glXGetProcAddressARB)},
    };
    for (const auto& f : own)
      if (std::strcmp(n, f.name) == 0) return f.proc;
    return nullptr;
  }
  return reinterpret_cast<RjGlxProc>(OSMesaGetProcAddress(n));
}

} // extern "C"

namespace rj::render {

bool glx_shim_active() {
  // RTLD_DEFAULT searches the global scope in load order: the executable first. Only when it
  // exports our definition does GLEW's lookup land here rather than in libGLX.
  void* found = ::dlsym(RTLD_DEFAULT, "glXGetProcAddressARB");
  return found == reinterpret_cast<void*>(&glXGetProcAddressARB);
}

} // namespace rj::render
