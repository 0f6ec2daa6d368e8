# The fuzz harnesses, one per reader of outside input. With RJ_FUZZ (clang) each is a libFuzzer
# executable, fuzz_NAME, that scripts/fuzz.sh runs; otherwise each replays its saved corpus,
# corpus/NAME/, as a test, so CI runs every input the fuzzing kept in seconds.
set(RJ_FUZZ_HARNESSES quantity material curve mesh vtp)
foreach(h ${RJ_FUZZ_HARNESSES})
  if(RJ_FUZZ)
    set(target fuzz_${h})
    add_executable(${target} fuzz_${h}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_replay_${h})
    add_executable(${target} fuzz_${h}.cpp replay_main.cpp)
    add_test(NAME FuzzReplay.${h} COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
    set_tests_properties(FuzzReplay.${h} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
  target_link_libraries(${target} PRIVATE rockjoint)
endforeach()
