# Scene loading and validation, units, the stability guard, output writers.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(cosim_common STATIC ${COMMON_SOURCES})
target_include_directories(cosim_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# cosim_grain_time_step (grain_service/engine): the DEM and Box2D step rules
# the guard judges a scene by, header-only.
target_link_libraries(cosim_common PUBLIC cosim_proto PNG::PNG cosim_grain_time_step)
