find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PNG REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
find_package(pugixml REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# FFTW makes the FFT MSD about ten times faster than Eigen's built-in kissfft; optional.
pkg_check_modules(FFTW3 IMPORTED_TARGET fftw3)

add_library(cellpotts
  analysis/furth.cpp
  analysis/msd.cpp
  analysis/pipeline.cpp
  analysis/population.cpp
  analysis/polarization.cpp
  analysis/statistics.cpp
  analysis/synthetic.cpp
  analysis/theory.cpp
  analysis/tracks.cpp
  io/tracks_csv.cpp
  io/tracks_trackmate.cpp
  io/checkpoint.cpp
  io/figures.cpp
  io/files.cpp
  io/analysis_output.cpp
  io/logging.cpp
  io/progress.cpp
  io/png.cpp
  io/trajectory.cpp
  model/crawling_cell/output.cpp
  model/crawling_cell/tracks.cpp
  model/model_file.cpp
  model/crawling_cell/config.cpp
  model/tissue.cpp
  model/tissue_wide_labels.cpp
  model/toml_input.cpp)
add_library(cellpotts::cellpotts ALIAS cellpotts)
set_target_properties(cellpotts PROPERTIES EXPORT_NAME cellpotts POSITION_INDEPENDENT_CODE ON)
cellpotts_configure_target(cellpotts)
if(FFTW3_FOUND)
  target_link_libraries(cellpotts PRIVATE PkgConfig::FFTW3)
  set_source_files_properties(analysis/msd.cpp PROPERTIES COMPILE_DEFINITIONS EIGEN_FFTW_DEFAULT)
endif()
target_link_libraries(cellpotts PUBLIC cellpotts::core spdlog::spdlog
                                PRIVATE cellpotts::xtensor
                                PRIVATE tomlplusplus::tomlplusplus pugixml::pugixml PNG::PNG Eigen3::Eigen Boost::boost PkgConfig::PLPLOT)

# The command-line driver.
# The kinds of model with commands of their own register themselves from their folders
# (cli/model_kinds.hpp): their adapters are compiled into the executable, not the library.
add_executable(cellpotts_cli cli/main.cpp cli/run_command.cpp cli/analyze_command.cpp cli/batch_command.cpp cli/batch_mpi.cpp
  cli/model_command.cpp cli/model_kinds.cpp cli/sweep_mpi.cpp
  cli/compare_command.cpp cli/theory_command.cpp
  model/crawling_cell/commands.cpp)
target_include_directories(cellpotts_cli PRIVATE cli)
set_target_properties(cellpotts_cli PROPERTIES OUTPUT_NAME cellpotts RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
cellpotts_configure_target(cellpotts_cli)
target_link_libraries(cellpotts_cli PRIVATE cellpotts::cellpotts)
# Sweeps over MPI ranks (`mpirun -np N cellpotts batch ...`, docs/cluster.md): on when an MPI
# library is found (Debian: libopenmpi-dev).
# The C API through the CXX component (the project enables no C compiler), without the
# deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(CELLPOTTS_WITH_MPI "Let cellpotts batch spread its runs over MPI ranks" ${MPI_CXX_FOUND})
if(CELLPOTTS_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "CELLPOTTS_WITH_MPI is on but no MPI library was found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  target_link_libraries(cellpotts_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(cellpotts_cli PRIVATE CELLPOTTS_HAVE_MPI)
  set(CELLPOTTS_MPIEXEC ${MPIEXEC_EXECUTABLE} CACHE INTERNAL "mpirun, for the tests")
  message(STATUS "cellpotts: batch over MPI (${MPIEXEC_EXECUTABLE})")
endif()

# The Python module `cellpotts` (lib/python, pybind11): on when pybind11 and Python's
# development files are found. Debian's numpy and pytest belong to /usr/bin/python3, so that
# interpreter is preferred over one earlier in PATH (pyenv, conda); -DPython3_EXECUTABLE=...
# chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(_cellpotts_python_default ON)
else()
  set(_cellpotts_python_default OFF)
endif()
option(CELLPOTTS_WITH_PYTHON "Build the Python module cellpotts (needs pybind11-dev and python3-dev)" ${_cellpotts_python_default})
if(CELLPOTTS_WITH_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "CELLPOTTS_WITH_PYTHON is on but pybind11 or Python's development files were not found "
                        "(apt-get install pybind11-dev python3-dev)")
  endif()
  set(CELLPOTTS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "the importable cellpotts package of this build")
  set(CELLPOTTS_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
  pybind11_add_module(cellpotts_python NO_EXTRAS python/module.cpp model/crawling_cell/python.cpp)  # no LTO: a minute of link time for nothing measurable
  set_target_properties(cellpotts_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CELLPOTTS_PYTHON_DIR}/cellpotts)
  target_link_libraries(cellpotts_python PRIVATE cellpotts::cellpotts)
  target_include_directories(cellpotts_python PRIVATE python)
  configure_file(python/cellpotts/__init__.py ${CELLPOTTS_PYTHON_DIR}/cellpotts/__init__.py COPYONLY)
  set(CELLPOTTS_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE STRING "Where `cmake --install` puts the Python package (relative to the prefix)")
  if(CELLPOTTS_INSTALL)
    install(DIRECTORY ${CELLPOTTS_PYTHON_DIR}/cellpotts DESTINATION ${CELLPOTTS_PYTHON_INSTALL_DIR} COMPONENT python
            PATTERN "__pycache__" EXCLUDE)
  endif()
  message(STATUS "cellpotts: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}) in ${CELLPOTTS_PYTHON_DIR}")
endif()
