cmake_minimum_required(VERSION 3.25)
project(granular_wave_cosim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The fuzz build (a separate build folder, clang only): the libraries that
# read outside input, instrumented for libFuzzer with AddressSanitizer and
# UndefinedBehaviorSanitizer, and the harnesses of tests/fuzz. Nothing else
# is built there, so it stays small (scripts/fuzz, scripts/test).
option(COSIM_FUZZ "Build the libFuzzer harnesses (clang; use a separate build folder)" OFF)
if(COSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COSIM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(COSIM_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  # -Wno-pass-failed: clang reports the fluid kernel's vectorization hint as
  # not honoured once the sanitizers instrument the loop.
  add_compile_options(-fsanitize=fuzzer-no-link ${COSIM_SANITIZERS} -g
                      -fno-omit-frame-pointer -Wno-pass-failed)
  add_link_options(${COSIM_SANITIZERS})
endif()
# GCC 12 at -O3 reports std::string concatenation as overlapping memcpy
# (GCC bug 105329, a false positive inside libstdc++).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

# Every dependency is a Debian package (scripts/bootstrap installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(box2d 2.4 REQUIRED)
find_package(cppzmq REQUIRED)
find_package(Protobuf REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# Open MPI: the decomposed fluid (cosim_fluid_mpi) and its tests under mpirun.
find_package(MPI REQUIRED COMPONENTS CXX)

enable_testing()

# A library from a glob of sources; while a library has no sources yet it is an
# interface target, so the tree configures at every stage of its growth.
function(cosim_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;INCLUDE;LINK" ${ARGN})
  if(ARG_SOURCES)
    add_library(${name} STATIC ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC ${ARG_INCLUDE})
    target_link_libraries(${name} PUBLIC ${ARG_LINK})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${ARG_INCLUDE})
    target_link_libraries(${name} INTERFACE ${ARG_LINK})
  endif()
endfunction()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(fluid_service)
add_subdirectory(grain_service)
if(COSIM_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(orchestrator)
add_subdirectory(client)
add_subdirectory(bench)
add_subdirectory(tests)

# The 100,000-grain column of scenes/dry_collapse_100k.pbtxt, made from the
# committed spl09 sample (generated data: not tracked, made at build time).
set(COLUMN_100K ${PROJECT_SOURCE_DIR}/scenes/samples/column_100k.csv)
add_custom_command(
  OUTPUT ${COLUMN_100K}
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/tile_sample.py
          ${PROJECT_SOURCE_DIR}/scenes/samples/spl09.csv --wide 20 --count 100000
          --block-width 0.01 > ${COLUMN_100K}.tmp
  COMMAND ${CMAKE_COMMAND} -E rename ${COLUMN_100K}.tmp ${COLUMN_100K}
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/tile_sample.py ${PROJECT_SOURCE_DIR}/scenes/samples/spl09.csv
  COMMENT "Tiling scenes/samples/column_100k.csv")
add_custom_target(tiled_samples ALL DEPENDS ${COLUMN_100K})
