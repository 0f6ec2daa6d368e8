# One executable per tools/rj-*.cpp; tools/common holds option parsing and error reporting.
file(GLOB RJ_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(rockjoint_cli STATIC ${RJ_CLI_SOURCES})
target_include_directories(rockjoint_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rockjoint_cli PUBLIC rockjoint Boost::program_options)

file(GLOB RJ_TOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rj-*.cpp)
foreach(src ${RJ_TOOLS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rockjoint_cli)
  # Only the drawing tools load VTK and OSMesa: they cost the others ~80 MB of memory.
  if(name MATCHES "^rj-(render|post)")
    target_link_libraries(${name} PRIVATE rockjoint_render)
  endif()
endforeach()
