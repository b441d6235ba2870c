# Fluid engine library: free-surface D2Q9 LBM and the 1D shallow-water model.
# No ZeroMQ here; the service executable (later) is a thin adapter over it.
# Rooms live in engine/ subfolders (lattice/, free_surface/, particle_coupling/).
file(GLOB_RECURSE FLUID_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
cosim_library(cosim_fluid SOURCES ${FLUID_ENGINE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine
              LINK cosim_common OpenMP::OpenMP_CXX)

# The fluid service's logic (no transport): one request in, one reply out.
file(GLOB FLUID_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
cosim_library(cosim_fluid_service SOURCES ${FLUID_SERVICE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/service
              LINK cosim_fluid cosim_common)
# The fused stream-collide kernel is compute-bound at SSE2; vector units of
# the build machine (AVX2/FMA) roughly double it. Off for portable binaries.
option(COSIM_FLUID_NATIVE "Build the fluid engine for the host CPU (-march=native)" ON)
if(COSIM_FLUID_NATIVE AND TARGET cosim_fluid)
  get_target_property(cosim_fluid_type cosim_fluid TYPE)
  if(NOT cosim_fluid_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(cosim_fluid PRIVATE -march=native)
  endif()
endif()
# sqrt without errno: the Smagorinsky model takes two per cell, and errno
# handling keeps them out of the vector loop. The kernel never takes the
# root of a negative number (sums of squares).
if(TARGET cosim_fluid)
  get_target_property(cosim_fluid_type cosim_fluid TYPE)
  if(NOT cosim_fluid_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(cosim_fluid PRIVATE -fno-math-errno)
  endif()
endif()

# The fluid service process: FluidServiceCore served over ZeroMQ.
add_executable(fluid_service main.cpp)
target_link_libraries(fluid_service PRIVATE cosim_fluid_service cosim_transport)
