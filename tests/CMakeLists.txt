# One GoogleTest executable per tests/<area>/test_*.cpp file.
# Files named test_*_long.cpp carry the ctest label "long" and are left out of
# the README's test command (scripts/test runs ctest -LE long); test_*_timing.cpp
# files run alone (RUN_SERIAL).
include(GoogleTest)

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(source ${TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(area ${dir} NAME)
  set(target ${area}_${name})
  add_executable(${target} ${source})
  # Each area links only its own library, so one area's build break does not
  # stop another's tests.
  if(area STREQUAL "fluid")
    set(area_library cosim_fluid)
  elseif(area STREQUAL "grain")
    set(area_library cosim_grain_scene)
  elseif(area STREQUAL "common")
    set(area_library cosim_common)
  elseif(area STREQUAL "monitor")
    set(area_library cosim_monitor)
  else()
    set(area_library cosim_orchestrator)
  endif()
  target_link_libraries(${target} PRIVATE ${area_library} GTest::gtest_main GTest::gmock)
  # Test doubles shared between areas.
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${target} PRIVATE COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             COSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(name MATCHES "_long$")
    gtest_discover_tests(${target} PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
  elseif(name MATCHES "_timing$")
    # Wall-time comparisons run alone: beside another test they time it.
    gtest_discover_tests(${target} PROPERTIES LABELS ${area} RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${target} PROPERTIES LABELS ${area} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Shell-level tests (bad-scene corpus, launcher) live in tests/cli; *_long.sh
# ones carry the label "long".
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  if(name MATCHES "_long$")
    # Left out of the README's test command (ctest -LE long), like test_*_long.cpp.
    set_tests_properties(cli_${name} PROPERTIES LABELS "cli;long" TIMEOUT 3600)
  else()
    set_tests_properties(cli_${name} PROPERTIES LABELS cli TIMEOUT 600)
  endif()
endforeach()
# The browser test exits 77 only when Chromium cannot run on the machine.
if(TEST cli_monitor_web)
  set_tests_properties(cli_monitor_web PROPERTIES SKIP_RETURN_CODE 77)
endif()
