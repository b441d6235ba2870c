# Scene loading and validation, units, the stability guard, output writers.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
# The version and the git commit (common/version.h), regenerated at every
# build and rewritten only when they change.
set(VERSION_INFO_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp)
add_custom_target(
  cosim_version_info
  BYPRODUCTS ${VERSION_INFO_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUTPUT=${VERSION_INFO_SOURCE} -P ${PROJECT_SOURCE_DIR}/cmake/write_version_info.cmake
  COMMENT "version ${PROJECT_VERSION} and git commit"
  VERBATIM)
add_library(cosim_common STATIC ${COMMON_SOURCES} ${VERSION_INFO_SOURCE})
add_dependencies(cosim_common cosim_version_info)
target_include_directories(cosim_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosim_common PUBLIC cosim_proto PNG::PNG ZLIB::ZLIB)
# The step rules of the grain engines (grain_service/engine: DEM and Box2D)
# and the hydraulic-radius rule of the fluid service (fluid_service/coupling),
# header-only: the guard judges a scene by the same rules the run uses.
target_link_libraries(cosim_common PUBLIC cosim_grain_time_step cosim_hydraulic_radius)
# The wire is a library of its own (cosim_transport): the services and the
# orchestrator link it, cosim_common stays free of ZeroMQ.
add_subdirectory(transport)
