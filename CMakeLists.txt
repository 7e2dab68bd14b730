# cranio: CT -> head surface -> normative atlas -> comparison.
# C is enabled as well as CXX because ITK's and VTK's HDF5 probes need it.
cmake_minimum_required(VERSION 3.25)
project(cranio VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CRANIO_WERROR "Treat warnings as errors (on in CI)" OFF)
option(CRANIO_BUILD_TESTS "Build the test suite" ON)
option(CRANIO_BUILD_BENCH "Build the benchmarks" ON)
# Builds and runs happen on the same machine (CI builds from source), so the
# hot loops may use every instruction the CPU has. Applied to all project
# targets alike, so Eigen's alignment assumptions agree across translation units.
option(CRANIO_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CranioWarnings)
include(CranioSanitizers)
include(CranioDependencies)

# Shared data (real scans and references) sits beside the checkout.
set(CRANIO_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    CACHE PATH "Folder with the shared real data sets")

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(synth)
add_subdirectory(segmentation)
add_subdirectory(surface)
add_subdirectory(registration)
add_subdirectory(atlas)
add_subdirectory(compare)
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(app)

if(CRANIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRANIO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# The fuzz targets: libFuzzer binaries with CRANIO_BUILD_FUZZ (clang),
# seed replayers otherwise.
add_subdirectory(fuzz)
