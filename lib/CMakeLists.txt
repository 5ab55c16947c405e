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
  io/config.cpp
  io/figures.cpp
  io/files.cpp
  io/analysis_output.cpp
  io/logging.cpp
  io/progress.cpp
  io/run_reader.cpp
  io/snapshot.cpp
  io/trajectory.cpp)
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
add_executable(cellpotts_cli cli/main.cpp cli/run_command.cpp cli/analyze_command.cpp cli/batch_command.cpp cli/compare_command.cpp cli/theory_command.cpp)
set_target_properties(cellpotts_cli PROPERTIES OUTPUT_NAME cellpotts RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
cellpotts_configure_target(cellpotts_cli)
target_link_libraries(cellpotts_cli PRIVATE cellpotts::cellpotts)
