cmake_minimum_required(VERSION 3.20)
project(cellpotts VERSION 0.1.0
        DESCRIPTION "3D cellular Potts model of migrating cells, and trajectory analysis"
        LANGUAGES CXX)

# Options default to "am I the top-level project", so add_subdirectory() users get only the library.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CELLPOTTS_TOP_LEVEL ON)
else()
  set(CELLPOTTS_TOP_LEVEL OFF)
endif()
# cellpotts::core (header-only, standard library only) is always there. The compiled library
# (I/O, analysis, logging, the command) and everything built on it are on for the top-level
# project and off under add_subdirectory(), where a host code usually wants only the engine.
option(CELLPOTTS_BUILD_LIBRARY "Build the compiled library cellpotts::cellpotts and the cellpotts command" ${CELLPOTTS_TOP_LEVEL})
option(CELLPOTTS_BUILD_TESTS "Build the test suite (needs the library)" ${CELLPOTTS_TOP_LEVEL})
option(CELLPOTTS_BUILD_EXAMPLES "Build the example programs (needs the library)" ${CELLPOTTS_TOP_LEVEL})
option(CELLPOTTS_BUILD_BENCHMARKS "Build the Google Benchmark programs (needs the library)" ${CELLPOTTS_TOP_LEVEL})
option(CELLPOTTS_INSTALL "Generate the install target" ${CELLPOTTS_TOP_LEVEL})
option(CELLPOTTS_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
set(CELLPOTTS_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (scripts/run-sanitizers.sh)")
option(CELLPOTTS_BUILD_FUZZERS "Build the libFuzzer harnesses in tests/fuzz (needs clang; scripts/fuzz.sh)" OFF)

if(CELLPOTTS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
option(CELLPOTTS_ASSERTIONS "Check what is too hot to check always (labels and sites in the sweep): CELLPOTTS_ASSERT aborts" OFF)
if(CELLPOTTS_ASSERTIONS OR CELLPOTTS_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_compile_definitions(CELLPOTTS_ASSERTIONS)
endif()
if(CELLPOTTS_SANITIZE)
  # Whole build, so that the header-only engine is instrumented wherever it is compiled.
  add_compile_options(-fsanitize=${CELLPOTTS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CELLPOTTS_SANITIZE})
endif()
if(CELLPOTTS_BUILD_FUZZERS)
  # Coverage instrumentation everywhere, so that libFuzzer sees the library's branches too.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
include(CellpottsTarget)

# The header-only engine: lattice, Hamiltonian terms, Metropolis sweep. Standard library only.
add_library(cellpotts_core INTERFACE)
add_library(cellpotts::core ALIAS cellpotts_core)
set_target_properties(cellpotts_core PROPERTIES EXPORT_NAME core)
target_include_directories(cellpotts_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(cellpotts_core INTERFACE cxx_std_20)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/cellpotts/version.hpp @ONLY)

# Opt-in xtensor views of lattices and fields (include/cellpotts/external/xtensor.hpp): on
# when xtensor is found; the compiled library needs it.
find_package(xtensor QUIET)
if(CELLPOTTS_BUILD_LIBRARY)
  set(_cellpotts_xtensor_default ON)
else()
  set(_cellpotts_xtensor_default ${xtensor_FOUND})
endif()
option(CELLPOTTS_WITH_XTENSOR "Provide cellpotts::xtensor (xtensor views of lattices and fields)" ${_cellpotts_xtensor_default})
if(CELLPOTTS_WITH_XTENSOR)
  if(NOT xtensor_FOUND)
    message(FATAL_ERROR "CELLPOTTS_WITH_XTENSOR (needed by CELLPOTTS_BUILD_LIBRARY) is on but xtensor was not found: "
                        "install libxtensor-dev, or configure with -DCELLPOTTS_BUILD_LIBRARY=OFF -DCELLPOTTS_WITH_XTENSOR=OFF")
  endif()
  add_library(cellpotts_xtensor INTERFACE)
  add_library(cellpotts::xtensor ALIAS cellpotts_xtensor)
  set_target_properties(cellpotts_xtensor PROPERTIES EXPORT_NAME xtensor)
  target_link_libraries(cellpotts_xtensor INTERFACE cellpotts::core xtensor)
endif()

if(CELLPOTTS_BUILD_LIBRARY)
  # The compiled library: logging, I/O and everything that needs outside packages.
  add_subdirectory(lib)
  if(CELLPOTTS_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
  if(CELLPOTTS_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(CELLPOTTS_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
  endif()
  if(CELLPOTTS_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
  endif()
elseif(CELLPOTTS_BUILD_TESTS OR CELLPOTTS_BUILD_EXAMPLES OR CELLPOTTS_BUILD_BENCHMARKS)
  message(STATUS "cellpotts: tests, examples and benchmarks need CELLPOTTS_BUILD_LIBRARY; not built")
endif()
if(CELLPOTTS_INSTALL)
  include(CellpottsInstall)
endif()
