# Fluid engine library: free-surface D2Q9 LBM and the 1D shallow-water model.
# No ZeroMQ here; the service executable (later) is a thin adapter over it.
file(GLOB FLUID_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_library(cosim_fluid STATIC ${FLUID_ENGINE_SOURCES})
target_include_directories(cosim_fluid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_link_libraries(cosim_fluid PUBLIC cosim_common OpenMP::OpenMP_CXX)
