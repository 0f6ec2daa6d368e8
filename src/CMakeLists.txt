# The solver library: one static library per layer, a folder of src/ each, in this order from
# the bottom (docs/engine.md has the diagram):
#   contact    the force-displacement laws (linear contact, parallel bond, smooth joint)
#   model      the model's state: particles, walls, material, the contact arrays
#   detect     neighbour search (cell grid)
#   io         file formats without model semantics: VTK XML, the material INI, atomic writes
#   surface    joint surfaces: meshes, import and export, conditioning, roughness, locating
#   joint      the joint surface as the model carries it, and its damage
#   solve      the time step: neighbours, forces (smooth joints against both walls' geometry)
#   state      the model state file and its ParaView companions
#   procedure  plain functions over the model: pack, bond, insert a joint, UCS, shear, ...
#   run        the shear run on disk: checkpoints, resume, signals, frames
#   post       strength envelopes and the report
# A layer sees the headers of the layers below it and no others: each gets an include folder in
# the build tree holding links to its own source folder and to those below it, so an upward
# #include does not compile; and each links only the layer under it (and so all below).
set(RJ_LAYERS contact model detect io surface joint solve state procedure run post)
set(below "")
set(visible "")
foreach(layer ${RJ_LAYERS})
  list(APPEND visible ${layer})
  set(include_dir ${CMAKE_BINARY_DIR}/layers/${layer})
  file(REMOVE_RECURSE ${include_dir})
  file(MAKE_DIRECTORY ${include_dir})
  foreach(v ${visible})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${v} ${include_dir}/${v} SYMBOLIC)
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(sources)
    add_library(rj_${layer} STATIC ${sources})
    set(scope PUBLIC)
  else() # header only (contact)
    add_library(rj_${layer} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(rj_${layer} ${scope} ${include_dir})
  if(below)
    target_link_libraries(rj_${layer} ${scope} rj_${below})
  endif()
  set(below ${layer})
endforeach()

target_link_libraries(rj_contact INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
# Material files (io/material_file.cpp) use the config-file syntax of Boost.ProgramOptions.
target_link_libraries(rj_io PRIVATE Boost::program_options)
# zlib compresses the .vtp blocks (io/vtk_xml.cpp), in the layout ParaView reads.
rj_require(ZLIB DEBIAN zlib1g-dev)
target_link_libraries(rj_io PRIVATE ZLIB::ZLIB)
target_link_libraries(rj_surface PRIVATE assimp::assimp)
# CGAL triangulates point-only scans (surface/triangulate.cpp): header-only, links GMP and MPFR.
rj_require(CGAL DEBIAN "libcgal-dev libgmp-dev libmpfr-dev")
target_link_libraries(rj_surface PRIVATE CGAL::CGAL)

# Everything, for the tools, the renderer and the tests.
add_library(rockjoint INTERFACE)
target_link_libraries(rockjoint INTERFACE rj_post)
target_compile_definitions(rockjoint INTERFACE RJ_VERSION="${PROJECT_VERSION}")
# The solver's hot loops are also compiled for AVX2 (solve/instruction_sets.hpp); without
# contractions into FMA, so that clone computes what the baseline does, bit for bit. Without
# errno from sqrt (which changes no result), the bonded pairs' lanes take it as one
# instruction (contact/bonded_pair_lanes.hpp).
set_source_files_properties(solve/cycle.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-math-errno;-Wno-psabi")
