# Grain engine library: the custom DEM and the Box2D adapter behind GrainEngine,
# plus sample generation. No ZeroMQ here.
file(GLOB GRAIN_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_library(cosim_grain STATIC ${GRAIN_ENGINE_SOURCES})
target_include_directories(cosim_grain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_link_libraries(cosim_grain PUBLIC cosim_common box2d::box2d Eigen3::Eigen)
