# Fluid engine library: free-surface D2Q9 LBM and the 1D shallow-water model.
# No ZeroMQ here; the service executable (later) is a thin adapter over it.
file(GLOB FLUID_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
cosim_library(cosim_fluid SOURCES ${FLUID_ENGINE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine
              LINK cosim_common OpenMP::OpenMP_CXX)

# The fluid service's logic (no transport): one request in, one reply out.
file(GLOB FLUID_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
cosim_library(cosim_fluid_service SOURCES ${FLUID_SERVICE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/service
              LINK cosim_fluid cosim_common)
