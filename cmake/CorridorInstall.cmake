# `cmake --install`: the corridor executable, the guidance plug-in interface
# headers, a CMake package config (find_package(Corridor) gives
# Corridor::guidance_plugin and Corridor::corridor), and under
# share/corridor the shipped configs and the example plug-ins.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CORRIDOR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Corridor)
set(CORRIDOR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/corridor)
file(STRINGS ${CMAKE_SOURCE_DIR}/include/corridor/guidance_plugin.h _version_line
     REGEX "^#define CORRIDOR_GUIDANCE_PLUGIN_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" CORRIDOR_GUIDANCE_PLUGIN_VERSION "${_version_line}")

install(TARGETS corridor EXPORT CorridorTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS corridor_guidance_plugin EXPORT CorridorTargets)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/corridor DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT CorridorTargets NAMESPACE Corridor:: DESTINATION ${CORRIDOR_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/CorridorConfig.cmake.in
  ${CMAKE_BINARY_DIR}/CorridorConfig.cmake
  INSTALL_DESTINATION ${CORRIDOR_INSTALL_CMAKEDIR}
  PATH_VARS CORRIDOR_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/CorridorConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/CorridorConfig.cmake ${CMAKE_BINARY_DIR}/CorridorConfigVersion.cmake
  DESTINATION ${CORRIDOR_INSTALL_CMAKEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/configs/ DESTINATION ${CORRIDOR_INSTALL_DATADIR}/configs)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/ DESTINATION ${CORRIDOR_INSTALL_DATADIR}/examples)
