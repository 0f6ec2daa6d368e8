# One GoogleTest executable per tests/test_*.cpp, each test registered with ctest.
include(GoogleTest)
# Seconds per test; the sanitized build runs 3-5 times slower, and its long physics tests with it.
if(RJ_SANITIZE)
  set(RJ_TEST_TIMEOUT 3600)
else()
  set(RJ_TEST_TIMEOUT 600)
endif()
file(GLOB RJ_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RJ_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rockjoint rockjoint_render rockjoint_cli GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE RJ_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                             RJ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # ctest runs one test per core (-j nproc): each on one thread, since OpenMP threads that
  # outnumber the cores stall at every barrier. Tests of thread independence set their own.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${RJ_TEST_TIMEOUT}
                       ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# The lanes of the bonded pairs against the scalar models, compiled as solve/cycle.cpp is.
set_source_files_properties(test_bonded_pair_lanes.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-math-errno;-Wno-psabi")

# Script tests: the tools as a user runs them, with signals.
add_test(NAME KillResume.Kill9AndSigtermThenResumeGiveTheUninterruptedFiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/kill-resume.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/test-work/kill-resume)
set_tests_properties(KillResume.Kill9AndSigtermThenResumeGiveTheUninterruptedFiles
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME DiskFull.EveryOutputIntoAFullOrReadOnlyFolderFailsInOneLineLeavingNothing
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/disk-full.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/test-work/disk-full)
set_tests_properties(DiskFull.EveryOutputIntoAFullOrReadOnlyFolderFailsInOneLineLeavingNothing
                     PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_NUM_THREADS=1")

# MPI: with -DROCKJOINT_MPI=ON, 2 ranks give the files of 1; without, a launcher of several
# processes is refused.
if(ROCKJOINT_MPI)
  set(_rj_ranks_test Ranks.SeriesAndSeedsAcrossTwoRanksGiveTheFilesOfOneProcess)
  set(_rj_mpi with)
else()
  set(_rj_ranks_test Ranks.WithoutMpiSeveralProcessesAreRefusedInOneLine)
  set(_rj_mpi without)
endif()
add_test(NAME ${_rj_ranks_test}
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/ranks.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/test-work/ranks ${_rj_mpi})
set_tests_properties(${_rj_ranks_test} PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1")

add_subdirectory(fuzz)

# The layers of src/ are enforced by the build (src/CMakeLists.txt): a file of the solve layer
# that includes a procedure header does not compile, and the same file does in the procedure
# layer (so the failure is the layering's, not a missing dependency's).
get_target_property(_rj_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(layer solve procedure)
  add_test(NAME Layers.ProcedureHeaderIncludedFrom_${layer}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${CMAKE_BINARY_DIR}/layers/${layer}
                   -isystem ${_rj_eigen_include} ${CMAKE_CURRENT_SOURCE_DIR}/layering/upward_include.cpp)
endforeach()
set_tests_properties(Layers.ProcedureHeaderIncludedFrom_solve PROPERTIES WILL_FAIL TRUE)
