# The grain engines' step rules (critical step, sub-step count), header-only
# and free of any dependency, so that the stability guard in cosim_common
# judges a scene by the same rule the engines run with.
cosim_library(cosim_grain_time_step INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine
              ${CMAKE_CURRENT_SOURCE_DIR}/engine/dem ${CMAKE_CURRENT_SOURCE_DIR}/engine/box2d
              ${CMAKE_CURRENT_SOURCE_DIR}/engine/lammps)

# Grain engine library: the custom DEM (engine/dem) and the Box2D adapter
# (engine/box2d) behind GrainEngine, sample generation, and the heap pour
# (experiments/). No scene schema and no ZeroMQ here.
file(GLOB_RECURSE GRAIN_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/experiments/*.cpp)
list(FILTER GRAIN_ENGINE_SOURCES EXCLUDE REGEX "/engine/lammps/")
cosim_library(cosim_grain SOURCES ${GRAIN_ENGINE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine ${CMAKE_CURRENT_SOURCE_DIR}/engine/dem
                      ${CMAKE_CURRENT_SOURCE_DIR}/engine/dem/contact_law
                      ${CMAKE_CURRENT_SOURCE_DIR}/engine/box2d ${CMAKE_CURRENT_SOURCE_DIR}/experiments
              LINK cosim_grain_time_step cosim_common box2d::box2d Eigen3::Eigen cosim_grain_lammps)

# The LAMMPS adapter (engine/lammps), its own library: it alone links LAMMPS
# and MPI. make_grain_engine (in cosim_grain) creates it, and it derives from
# GrainEngine (in cosim_grain): the two static libraries reference each other.
find_package(LAMMPS REQUIRED)
cosim_library(cosim_grain_lammps SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/engine/lammps/lammps_engine.cpp
              ${CMAKE_CURRENT_SOURCE_DIR}/engine/lammps/lammps_ranks.cpp
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine/lammps ${CMAKE_CURRENT_SOURCE_DIR}/engine
              LINK cosim_grain_time_step cosim_common LAMMPS::lammps)
target_link_libraries(cosim_grain_lammps PUBLIC cosim_grain)

# From a scene to a ready engine (walls, grains, gate, sub-steps), the deposit
# analysis and the grain output writers.
file(GLOB GRAIN_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
cosim_library(cosim_grain_scene SOURCES ${GRAIN_SCENE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/scene
              LINK cosim_grain cosim_common)

# Command-line tools: grain_service/tools/<name>.cpp becomes grain_<name>.
file(GLOB GRAIN_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
foreach(source ${GRAIN_TOOL_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(grain_${name} ${source})
  target_link_libraries(grain_${name} PRIVATE cosim_grain_scene cosim_common)
endforeach()

# The grain service's logic (no transport): one request in, one reply out.
file(GLOB GRAIN_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
cosim_library(cosim_grain_service SOURCES ${GRAIN_SERVICE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/service
              LINK cosim_grain_scene cosim_common)

# The grain service process: GrainServiceCore served over ZeroMQ.
add_executable(grain_service main.cpp)
target_link_libraries(grain_service PRIVATE cosim_grain_service cosim_transport)
