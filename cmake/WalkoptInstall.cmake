# `cmake --install` (and `make install PREFIX=...`): headers, the library, the
# CLI and an exported CMake package, so that a downstream project can do
#   find_package(walkopt REQUIRED)
#   target_link_libraries(app PRIVATE walkopt::walkopt)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(WALKOPT_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/walkopt")
set_target_properties(walkopt PROPERTIES EXPORT_NAME walkopt)

install(TARGETS walkopt EXPORT walkoptTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET walkopt_cli)
  set_target_properties(walkopt_cli PROPERTIES
                        INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS walkopt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/walkopt"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES "${PROJECT_BINARY_DIR}/include/walkopt/version.h"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/walkopt)
install(EXPORT walkoptTargets NAMESPACE walkopt::
        DESTINATION ${WALKOPT_CMAKE_DIR})

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/walkoptConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/walkoptConfig.cmake"
  INSTALL_DESTINATION ${WALKOPT_CMAKE_DIR})
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/walkoptConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/walkoptConfig.cmake"
              "${PROJECT_BINARY_DIR}/walkoptConfigVersion.cmake"
        DESTINATION ${WALKOPT_CMAKE_DIR})
