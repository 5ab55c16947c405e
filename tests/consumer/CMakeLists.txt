# A separate project that uses the installed cellpotts package, as a modeller would.
cmake_minimum_required(VERSION 3.20)
project(cellpotts_consumer LANGUAGES CXX)
find_package(cellpotts 0.1 REQUIRED)

add_executable(header_only_consumer header_only.cpp)
target_link_libraries(header_only_consumer PRIVATE cellpotts::core)

add_executable(library_consumer library.cpp)
target_link_libraries(library_consumer PRIVATE cellpotts::cellpotts)
