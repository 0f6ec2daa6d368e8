# The off-screen renderer: VTK drawing into an OSMesa context the program owns (see
# docs/rendering.md for why the link options below are needed).
file(GLOB RJ_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockjoint_render STATIC ${RJ_RENDER_SOURCES})
target_include_directories(rockjoint_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# VTK's headers are not -Wall -Wextra clean; treat them as system headers.
get_target_property(_rj_vtk_inc VTK::CommonCore INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(rockjoint_render SYSTEM PRIVATE ${_rj_vtk_inc})
# libOSMesa must be a direct dependency of every executable, placed before the GL libraries
# VTK pulls in, so that VTK's direct GL 1.1 calls (glGetString, glViewport, ...) bind to
# OSMesa's implementation rather than to glvnd's dispatch, which has no context.
target_link_libraries(rockjoint_render PUBLIC rockjoint "-Wl,--no-as-needed" PkgConfig::OSMESA
                                              ${VTK_LIBRARIES} ${CMAKE_DL_LIBS})
# GLEW (inside libvtkglew) looks up GL functions through glXGetProcAddressARB; the executable
# must export this library's forwarding definitions so they win over libGLX's.
target_link_options(rockjoint_render INTERFACE -rdynamic)
vtk_module_autoinit(TARGETS rockjoint_render MODULES ${VTK_LIBRARIES})
