# A host code that vendors cellpotts as a subfolder and uses only the engine, with every
# third-party package unavailable (as {fmt}'s test/add-subdirectory-test).
cmake_minimum_required(VERSION 3.20)
project(cellpotts_add_subdirectory_test LANGUAGES CXX)
foreach(p xtensor xtl spdlog fmt tomlplusplus pugixml PNG ZLIB Eigen3 Boost Catch2 benchmark GTest PkgConfig)
  set(CMAKE_DISABLE_FIND_PACKAGE_${p} ON)
endforeach()
add_subdirectory(${CELLPOTTS_SOURCE_DIR} cellpotts)
if(TARGET cellpotts::cellpotts)
  message(FATAL_ERROR "add_subdirectory built the compiled library by default")
endif()
add_executable(header_only_consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/header_only.cpp)
target_link_libraries(header_only_consumer PRIVATE cellpotts::core)
