# Fluid engine library: free-surface D2Q9 LBM and the 1D shallow-water model,
# in their own units, with no scene types and no ZeroMQ. Rooms live in engine/
# subfolders (lattice/, free_surface/, particle_coupling/).
file(GLOB_RECURSE FLUID_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
list(FILTER FLUID_ENGINE_SOURCES EXCLUDE REGEX "/engine/decomposition/")
cosim_library(cosim_fluid SOURCES ${FLUID_ENGINE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine
              LINK cosim_common OpenMP::OpenMP_CXX)

# The engine decomposed over MPI ranks (engine/decomposition): its own
# library, the only fluid target linking MPI, so that the single-process
# engine, the models and the service do not. Its planner (slab_plan.h) is a
# header that needs nothing.
file(GLOB FLUID_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/decomposition/*.cpp)
cosim_library(cosim_fluid_mpi SOURCES ${FLUID_MPI_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine
              LINK cosim_fluid MPI::MPI_CXX)

# The hydraulic-radius rule alone, header-only: the stability guard in
# cosim_common links it, so that the guard, `cosim check` and the fluid
# service derive kappa one way.
add_library(cosim_hydraulic_radius INTERFACE)
target_include_directories(cosim_hydraulic_radius INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/coupling)

# The fluid models: the engines built from a scene (model/), in SI units, with
# their probes, outputs, checkpoints, and the grain-fluid coupling on the
# fluid side (coupling/).
file(GLOB FLUID_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cpp)
cosim_library(cosim_fluid_model SOURCES ${FLUID_MODEL_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/model ${CMAKE_CURRENT_SOURCE_DIR}/coupling
              LINK cosim_fluid cosim_common cosim_hydraulic_radius)

# The fluid service's logic (no transport): one request in, one reply out.
file(GLOB FLUID_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
cosim_library(cosim_fluid_service SOURCES ${FLUID_SERVICE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/service
              LINK cosim_fluid_model cosim_common)

# The engine, its decomposed form and the models share their compile
# options: the models' SI arithmetic (load conversion, buoyancy) must round
# the same way as it always has, the decomposed sweep as the single-process
# one (bit-identical results), and -march=native lets the compiler fuse
# multiply-adds.
foreach(fluid_target cosim_fluid cosim_fluid_mpi cosim_fluid_model)
  get_target_property(fluid_target_type ${fluid_target} TYPE)
  if(fluid_target_type STREQUAL "INTERFACE_LIBRARY")
    continue()
  endif()
  # The fused stream-collide kernel is compute-bound at SSE2; vector units of
  # the build machine (AVX2/FMA) roughly double it. Off for portable binaries.
  option(COSIM_FLUID_NATIVE "Build the fluid engine for the host CPU (-march=native)" ON)
  if(COSIM_FLUID_NATIVE)
    target_compile_options(${fluid_target} PRIVATE -march=native)
  endif()
  # sqrt without errno: the Smagorinsky model takes two per cell, and errno
  # handling keeps them out of the vector loop. The kernel never takes the
  # root of a negative number (sums of squares).
  target_compile_options(${fluid_target} PRIVATE -fno-math-errno)
endforeach()

# The fluid service process: FluidServiceCore served over ZeroMQ.
add_executable(fluid_service main.cpp)
target_link_libraries(fluid_service PRIVATE cosim_fluid_service cosim_transport)
