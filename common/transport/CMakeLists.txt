# The wire between the orchestrator and the services: framing, endpoints,
# liveness, the stop signal, the serve loop and the services' common main.
# Both sides link it; it knows no engine and no coupling scheme.
file(GLOB TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
cosim_library(cosim_transport SOURCES ${TRANSPORT_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
              LINK cosim_common cosim_proto cppzmq Threads::Threads)
