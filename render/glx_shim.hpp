#pragma once
// Debian's VTK loads OpenGL through GLEW built for GLX, which asks glvnd's glXGetProcAddressARB
// for every entry point; without a GLX context glvnd returns nothing. This library therefore
// defines the few glX functions GLEW calls and forwards them to OSMesa. They only take effect
// when the executable exports them (-rdynamic, set on rockjoint_render as an INTERFACE link
// option), because the dynamic linker then finds them before libGLX's.

namespace rj::render {

// Returns true when the symbol glXGetProcAddressARB that GLEW will bind to is ours, i.e. the
// executable was linked with -rdynamic. Referencing it also keeps the shim object in the link
// (it lives in a static library and nothing else refers to it).
bool glx_shim_active();

} // namespace rj::render
