# Install rules and the exported package, one export set per component, so that
# find_package(cellpotts COMPONENTS core) needs no third-party package at all:
#   core      cellpotts::core       header-only engine (standard library only)
#   xtensor   cellpotts::xtensor    xtensor views of lattices and fields (needs xtensor)
#   cellpotts cellpotts::cellpotts  compiled library: I/O, analysis, logging (needs spdlog, ...)
include(CMakePackageConfigHelpers)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/cellpotts)
set(CELLPOTTS_INSTALLED_COMPONENTS core)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cellpotts DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/cellpotts/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cellpotts)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/cellpotts)
# The documentation, and the examples as a project that builds against this installation alone
# (examples/CMakeLists.txt; starter/ is the one to copy). tests/consumer builds them from here.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/cellpotts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cellpotts/examples
        PATTERN "__pycache__" EXCLUDE)

install(TARGETS cellpotts_core EXPORT cellpotts-core-targets INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cellpotts-core-targets NAMESPACE cellpotts:: DESTINATION ${config_dir})
if(TARGET cellpotts_xtensor)
  list(APPEND CELLPOTTS_INSTALLED_COMPONENTS xtensor)
  install(TARGETS cellpotts_xtensor EXPORT cellpotts-xtensor-targets)
  install(EXPORT cellpotts-xtensor-targets NAMESPACE cellpotts:: DESTINATION ${config_dir})
endif()
if(TARGET cellpotts)
  list(APPEND CELLPOTTS_INSTALLED_COMPONENTS cellpotts)
  install(TARGETS cellpotts_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS cellpotts EXPORT cellpotts-cellpotts-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT cellpotts-cellpotts-targets NAMESPACE cellpotts:: DESTINATION ${config_dir})
endif()
if(FFTW3_FOUND)
  set(CELLPOTTS_USES_FFTW ON)
else()
  set(CELLPOTTS_USES_FFTW OFF)
endif()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cellpottsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cellpottsConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cellpottsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cellpottsConfig.cmake ${PROJECT_BINARY_DIR}/cellpottsConfigVersion.cmake
        DESTINATION ${config_dir})
