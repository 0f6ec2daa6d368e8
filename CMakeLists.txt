cmake_minimum_required(VERSION 3.20)
# C as well as CXX: Debian's VTK config needs MPI's C target.
project(rockjoint VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)

# Checked builds: scripts/run-tests.sh --sanitize (the suite under ASan and UBSan) and
# scripts/fuzz.sh (the libFuzzer harnesses of tests/fuzz, with clang).
option(RJ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RJ_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
if(RJ_SANITIZE OR RJ_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RJ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "rockjoint: RJ_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(Require)

rj_require(Eigen3 3.3 NO_MODULE DEBIAN libeigen3-dev)
rj_require(assimp DEBIAN libassimp-dev)
rj_require(Boost 1.74 COMPONENTS program_options DEBIAN libboost-program-options-dev)
rj_require(GTest DEBIAN "libgtest-dev libgmock-dev")
rj_require(OpenMP DEBIAN "g++ (libgomp)")
rj_require(VTK 9 COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingCore
           RenderingOpenGL2 InteractionStyle RenderingFreeType ChartsCore ViewsContext2D
           RenderingContextOpenGL2 RenderingAnnotation DEBIAN libvtk9-dev)
# MPI (Debian's Open MPI): rj-shear shares a series' runs and rj-calibrate a trial's seeds
# between ranks (docs/cluster.md). Off, the default: every tool is one process, as always.
option(ROCKJOINT_MPI "Build rj-shear and rj-calibrate to share their work between MPI ranks" OFF)
if(ROCKJOINT_MPI)
  rj_require(MPI COMPONENTS CXX DEBIAN "libopenmpi-dev openmpi-bin")
endif()
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "rockjoint: pkg-config not found: install the Debian package pkg-config")
endif()
pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
if(NOT OSMESA_FOUND)
  message(FATAL_ERROR "rockjoint: OSMesa not found: install the Debian package libosmesa6-dev")
endif()

add_subdirectory(src)
add_subdirectory(render)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
