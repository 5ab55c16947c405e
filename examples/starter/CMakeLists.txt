# A model of one's own, as a project of its own: copy this folder, rename the project and the
# file, and build it against an installed cellpotts:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where cellpotts is installed> && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(my_model LANGUAGES CXX)
if(NOT TARGET cellpotts::cellpotts)
  find_package(cellpotts 0.1 REQUIRED)  # cellpotts::core alone needs no other package
endif()
add_executable(my_model my_model.cpp)
target_link_libraries(my_model PRIVATE cellpotts::cellpotts)
