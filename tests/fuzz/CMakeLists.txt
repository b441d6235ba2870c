# libFuzzer harnesses, built only in the fuzz build (COSIM_FUZZ=ON, clang):
# fuzz_<name>.cpp becomes the executable fuzz_<name>. Each has a short ctest
# run (label "fuzz"); scripts/fuzz runs them long.
set(FUZZ_HARNESSES frame_decoder grain_file scene fluid_service grain_service)
set(FUZZ_LINK_frame_decoder cosim_transport)
set(FUZZ_LINK_grain_file cosim_common)
set(FUZZ_LINK_scene cosim_common)
set(FUZZ_LINK_fluid_service cosim_fluid_service cosim_transport)
set(FUZZ_LINK_grain_service cosim_grain_service cosim_transport)

# Inputs of the short run in ctest: enough to pass every seed and mutate a
# while, small enough for the default test run.
set(COSIM_FUZZ_SHORT_RUNS 20000 CACHE STRING "Inputs per harness in the ctest fuzz runs")
set(COSIM_FUZZ_SHORT_SECONDS 20 CACHE STRING "Time limit per harness in the ctest fuzz runs")

add_custom_target(fuzzers)
foreach(harness ${FUZZ_HARNESSES})
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE ${FUZZ_LINK_${harness}})
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${harness} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${harness} PRIVATE COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzzers fuzz_${harness})
  add_test(NAME fuzz_${harness}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --build ${PROJECT_BINARY_DIR}
                   --runs ${COSIM_FUZZ_SHORT_RUNS} --seconds ${COSIM_FUZZ_SHORT_SECONDS}
                   ${harness})
  set_tests_properties(fuzz_${harness} PROPERTIES LABELS "fuzz;behaviour" TIMEOUT 300)
endforeach()
