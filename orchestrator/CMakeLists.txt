# The orchestrator: the lockstep loop over participants (coupling/), output
# scheduling, progress and the run folder (runner/). The `orchestrator`
# executable is what scripts/cosim runs.
file(GLOB ORCHESTRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp)
cosim_library(cosim_orchestrator SOURCES ${ORCHESTRATOR_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/runner ${CMAKE_CURRENT_SOURCE_DIR}/coupling
              LINK cosim_fluid_service cosim_grain cosim_common)
add_executable(orchestrator main.cpp)
target_link_libraries(orchestrator PRIVATE cosim_orchestrator)
