# Install rules and the exported package: find_package(cellpotts) gives cellpotts::core
# (header-only engine) and cellpotts::cellpotts (compiled library).
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cellpotts DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/cellpotts/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cellpotts)
install(TARGETS cellpotts_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cellpotts_core cellpotts_xtensor cellpotts EXPORT cellpotts-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/cellpotts)
install(EXPORT cellpotts-targets NAMESPACE cellpotts:: DESTINATION ${config_dir})
export(EXPORT cellpotts-targets NAMESPACE cellpotts:: FILE ${PROJECT_BINARY_DIR}/cellpotts-targets.cmake)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cellpottsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cellpottsConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cellpottsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cellpottsConfig.cmake ${PROJECT_BINARY_DIR}/cellpottsConfigVersion.cmake
        DESTINATION ${config_dir})
