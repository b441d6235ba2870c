# The orchestrator: the lockstep loop over participants (coupling/), output
# scheduling, progress and the run folder (runner/). The `orchestrator`
# executable is what scripts/cosim runs.
file(GLOB ORCHESTRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp)
cosim_library(cosim_orchestrator SOURCES ${ORCHESTRATOR_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/runner ${CMAKE_CURRENT_SOURCE_DIR}/coupling
              LINK cosim_fluid_service cosim_grain_service cosim_common)
add_executable(orchestrator main.cpp)
target_link_libraries(orchestrator PRIVATE cosim_orchestrator)

# The orchestrator's side of the wire: RemoteParticipant, a service in
# another process reached through cosim_transport.
file(GLOB REMOTE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/remote/*.cpp)
cosim_library(cosim_remote SOURCES ${REMOTE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/remote ${CMAKE_CURRENT_SOURCE_DIR}/coupling
              LINK cosim_transport cosim_common)
target_link_libraries(cosim_orchestrator PUBLIC cosim_remote)

# Live monitoring: the frame publisher, a RunObserver on a ZeroMQ PUB socket.
file(GLOB MONITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/monitor/*.cpp)
cosim_library(cosim_monitor SOURCES ${MONITOR_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/monitor
              LINK cosim_orchestrator cppzmq cosim_proto Threads::Threads)
target_link_libraries(orchestrator PRIVATE cosim_monitor)
