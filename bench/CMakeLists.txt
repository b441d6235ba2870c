# Benchmarks print key=value lines and never fail on timing. Like the tests,
# each links only its area's library: bench_fluid* the fluid models and engine,
# bench_grain* the grain engines, bench_fluid_ranks the decomposed fluid (MPI),
# others the orchestrator.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(name MATCHES "^bench_fluid_ranks")
    set(bench_library cosim_fluid_mpi)  # the decomposed fluid, under mpirun
  elseif(name MATCHES "^bench_fluid")
    set(bench_library cosim_fluid_model)
  elseif(name MATCHES "^bench_grain")
    set(bench_library cosim_grain)
  else()
    set(bench_library cosim_orchestrator)
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${bench_library} benchmark::benchmark OpenMP::OpenMP_CXX)
endforeach()
