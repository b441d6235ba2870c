# Benchmarks print key=value lines and never fail on timing.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cosim_runner cosim_fluid cosim_grain cosim_common
                        benchmark::benchmark OpenMP::OpenMP_CXX)
endforeach()
