# Grain engine library: the custom DEM and the Box2D adapter behind GrainEngine,
# plus sample generation. No ZeroMQ here.
file(GLOB_RECURSE GRAIN_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/experiments/*.cpp)
cosim_library(cosim_grain SOURCES ${GRAIN_ENGINE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/engine ${CMAKE_CURRENT_SOURCE_DIR}/engine/dem
                      ${CMAKE_CURRENT_SOURCE_DIR}/engine/box2d ${CMAKE_CURRENT_SOURCE_DIR}/scene
                      ${CMAKE_CURRENT_SOURCE_DIR}/experiments
              LINK cosim_common box2d::box2d Eigen3::Eigen)

# Command-line tools: grain_service/tools/<name>.cpp becomes grain_<name>.
file(GLOB GRAIN_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
foreach(source ${GRAIN_TOOL_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(grain_${name} ${source})
  target_link_libraries(grain_${name} PRIVATE cosim_grain cosim_common)
endforeach()

# The grain service's logic (no transport): one request in, one reply out.
file(GLOB GRAIN_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
cosim_library(cosim_grain_service SOURCES ${GRAIN_SERVICE_SOURCES}
              INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/service
              LINK cosim_grain cosim_common)

# The grain service process: GrainServiceCore served over ZeroMQ.
add_executable(grain_service main.cpp)
target_link_libraries(grain_service PRIVATE cosim_grain_service cosim_transport)
