# The solver library: one folder per area, all compiled into librockjoint.
file(GLOB_RECURSE RJ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockjoint STATIC ${RJ_SOURCES})
target_include_directories(rockjoint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rockjoint PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE assimp::assimp)
# Material files (io/material_file.cpp) use the config-file syntax of Boost.ProgramOptions.
target_link_libraries(rockjoint PRIVATE Boost::program_options)
# zlib compresses the .vtp blocks (io/vtk_xml.cpp), in the layout ParaView reads.
rj_require(ZLIB DEBIAN zlib1g-dev)
target_link_libraries(rockjoint PRIVATE ZLIB::ZLIB)
target_compile_definitions(rockjoint PUBLIC RJ_VERSION="${PROJECT_VERSION}")
# CGAL triangulates point-only scans (surface/triangulate.cpp): header-only, links GMP and MPFR.
rj_require(CGAL DEBIAN "libcgal-dev libgmp-dev libmpfr-dev")
target_link_libraries(rockjoint PRIVATE CGAL::CGAL)
