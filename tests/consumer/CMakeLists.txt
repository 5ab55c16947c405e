# A separate project that uses the installed cellpotts package, as a modeller would.
# CONSUMER_CORE_ONLY=ON asks for the header-only engine alone (no third-party package).
cmake_minimum_required(VERSION 3.20)
project(cellpotts_consumer LANGUAGES CXX)
option(CONSUMER_CORE_ONLY "Use only find_package(cellpotts COMPONENTS core)" OFF)

if(CONSUMER_CORE_ONLY)
  find_package(cellpotts 0.1 REQUIRED COMPONENTS core)
  if(TARGET cellpotts::cellpotts OR TARGET cellpotts::xtensor)
    message(FATAL_ERROR "COMPONENTS core loaded more than the core")
  endif()
else()
  find_package(cellpotts 0.1 REQUIRED)
endif()

add_executable(header_only_consumer header_only.cpp)
target_link_libraries(header_only_consumer PRIVATE cellpotts::core)

if(NOT CONSUMER_CORE_ONLY)
  add_executable(library_consumer library.cpp)
  target_link_libraries(library_consumer PRIVATE cellpotts::cellpotts)
endif()
