# The example programs. Built with the project, or on their own against an installed cellpotts
# (they are installed to share/cellpotts/examples):
#   cmake -S <prefix>/share/cellpotts/examples -B build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build
# starter/ is the smallest project of one's own: copy it, rename it, build it the same way.
set(cellpotts_examples 010-single-cell 020-custom-term 030-cell-sorting-2d 040-act-cell-2d 050-growing-cluster 060-custom-driver 070-large-tissue)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)  # on their own
  cmake_minimum_required(VERSION 3.20)
  project(cellpotts_examples LANGUAGES CXX)
  find_package(cellpotts 0.1 REQUIRED)
endif()
add_subdirectory(starter)
foreach(example IN LISTS cellpotts_examples)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE cellpotts::cellpotts)  # C++20 comes with the target
  if(COMMAND cellpotts_configure_target)  # this project's warnings, when built inside it
    cellpotts_configure_target(${example})
  endif()
endforeach()
