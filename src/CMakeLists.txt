# The solver library: one folder per area, all compiled into librockjoint.
file(GLOB_RECURSE RJ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockjoint STATIC ${RJ_SOURCES})
target_include_directories(rockjoint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rockjoint PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE assimp::assimp)
target_compile_definitions(rockjoint PUBLIC RJ_VERSION="${PROJECT_VERSION}")
