# The run layer: drives the models of a scene step by step, schedules outputs,
# writes probes.csv and summary.json, shows progress. cosim_app is the
# executable behind scripts/cosim.
file(GLOB RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp)
cosim_library(cosim_runner SOURCES ${RUNNER_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/runner
              LINK cosim_fluid cosim_grain cosim_common)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cosim_app.cpp)
  add_executable(cosim_app cosim_app.cpp)
  target_link_libraries(cosim_app PRIVATE cosim_runner)
endif()
