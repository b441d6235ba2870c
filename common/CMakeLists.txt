# Scene loading and validation, units, the stability guard, output writers.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(cosim_common STATIC ${COMMON_SOURCES})
target_include_directories(cosim_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosim_common PUBLIC cosim_proto PNG::PNG ZLIB::ZLIB)
# The hydraulic-radius rule the guard shares with the fluid service (a
# header-only target of fluid_service/).
target_link_libraries(cosim_common PUBLIC cosim_hydraulic_radius)
# The wire is a library of its own (cosim_transport): the services and the
# orchestrator link it, cosim_common stays free of ZeroMQ.
add_subdirectory(transport)
