# The package as users consume it. MODE:
#   full       install the build tree, then build and run a project that uses every component;
#   core-only  configure and install cellpotts itself with the library and xtensor off and every
#              third-party package disabled, then build and run a core-only consumer against it,
#              and a core-only consumer against the full installation with every package disabled.
# Arguments: MODE, BUILD_DIR (the cellpotts build), PROJECT_DIR (cellpotts source), SOURCE_DIR (the
# consumer), WORK_DIR (scratch).
set(third_party xtensor xtl spdlog fmt tomlplusplus pugixml PNG ZLIB Eigen3 Boost Catch2 benchmark GTest PkgConfig Threads)
set(disabled)
foreach(p IN LISTS third_party)
  list(APPEND disabled -DCMAKE_DISABLE_FIND_PACKAGE_${p}=ON)
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}")
  endif()
endfunction()

function(consumer prefix build core_only)
  if(core_only)
    set(extra -DCONSUMER_CORE_ONLY=ON ${disabled})
    set(exes header_only_consumer)
  else()
    set(extra)
    set(exes header_only_consumer library_consumer)
  endif()
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${build} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${extra})
  run(${CMAKE_COMMAND} --build ${build})
  foreach(exe IN LISTS exes)
    run(${build}/${exe})
  endforeach()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
if(MODE STREQUAL "full")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
  consumer(${WORK_DIR}/prefix ${WORK_DIR}/build OFF)
  # The same full installation, asked for the core only with every other package disabled.
  consumer(${WORK_DIR}/prefix ${WORK_DIR}/build-core-only ON)
  # The installed docs, and the installed examples built from the installation alone.
  foreach(f share/doc/cellpotts/README.md share/doc/cellpotts/design.md share/doc/cellpotts/extending.md
            share/cellpotts/examples/CMakeLists.txt share/cellpotts/examples/starter/my_model.cpp)
    if(NOT EXISTS ${WORK_DIR}/prefix/${f})
      message(FATAL_ERROR "the installation lacks ${f}")
    endif()
  endforeach()
  run(${CMAKE_COMMAND} -S ${WORK_DIR}/prefix/share/cellpotts/examples -B ${WORK_DIR}/build-examples
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/build-examples -j 2)
  run(${WORK_DIR}/build-examples/starter/my_model)
  run(${WORK_DIR}/build-examples/010-single-cell --radius 6 --mcs 20)
  run(${WORK_DIR}/build-examples/030-cell-sorting-2d --help)
elseif(MODE STREQUAL "core-only")
  run(${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/cellpotts -DCMAKE_BUILD_TYPE=Release
      -DCELLPOTTS_BUILD_LIBRARY=OFF -DCELLPOTTS_WITH_XTENSOR=OFF -DCELLPOTTS_INSTALL=ON ${disabled})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/cellpotts)
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/cellpotts --prefix ${WORK_DIR}/prefix)
  if(EXISTS ${WORK_DIR}/prefix/lib/cmake/cellpotts/cellpotts-cellpotts-targets.cmake)
    message(FATAL_ERROR "a core-only installation holds the library's targets")
  endif()
  consumer(${WORK_DIR}/prefix ${WORK_DIR}/build ON)
else()
  message(FATAL_ERROR "MODE must be full or core-only")
endif()
