# Installs the SDK: public headers, sfx_add_plugin(), and a relocatable package config so that
# `find_package(sfx)` works from any install prefix.
include(CMakePackageConfigHelpers)
set(SFX_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/sfx")

install(DIRECTORY include/sfx DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sfxTargets NAMESPACE sfx:: DESTINATION "${SFX_CMAKE_INSTALL_DIR}")
configure_package_config_file(cmake/sfxConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/sfxConfig.cmake"
  INSTALL_DESTINATION "${SFX_CMAKE_INSTALL_DIR}"
  PATH_VARS SFX_PLUGIN_INSTALL_DIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/sfxConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/sfxConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/sfxConfigVersion.cmake"
  cmake/sfxPlugin.cmake
  DESTINATION "${SFX_CMAKE_INSTALL_DIR}")
