# The coupling library: the lockstep loop and its schemes over the
# Participant interface, checkpoints (coupling/), output scheduling, progress
# and the run folder (runner/). It links no engine and no service core: the
# programs that compose a run hand it its participants.
file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp)
cosim_library(cosim_coupling SOURCES ${COUPLING_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/runner ${CMAKE_CURRENT_SOURCE_DIR}/coupling
              LINK cosim_common cosim_proto)

# The orchestrator's side of the wire: RemoteParticipant, a service in
# another process reached through cosim_transport.
file(GLOB REMOTE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/remote/*.cpp)
cosim_library(cosim_remote SOURCES ${REMOTE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/remote
              LINK cosim_coupling cosim_transport)

# The in-process mode: the services' cores behind the Participant interface,
# in the program that composes them. The only orchestrator target that links
# the engines.
file(GLOB IN_PROCESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/in_process/*.cpp)
cosim_library(cosim_in_process SOURCES ${IN_PROCESS_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/in_process
              LINK cosim_coupling cosim_fluid_service cosim_grain_service)

# Live monitoring: the frame publisher, a RunObserver on a ZeroMQ PUB socket.
file(GLOB MONITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/monitor/*.cpp)
cosim_library(cosim_monitor SOURCES ${MONITOR_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/monitor
              LINK cosim_coupling cppzmq cosim_proto Threads::Threads)

# Everything the orchestrator program composes (coupling, both kinds of
# participant), for it and for the tests and benchmarks that run whole scenes.
add_library(cosim_orchestrator INTERFACE)
target_link_libraries(cosim_orchestrator INTERFACE cosim_coupling cosim_remote cosim_in_process)

# The `orchestrator` executable is what scripts/cosim runs.
add_executable(orchestrator main.cpp)
target_link_libraries(orchestrator PRIVATE cosim_orchestrator cosim_monitor)
