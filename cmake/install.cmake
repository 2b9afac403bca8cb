# Install the headers and a relocatable CMake package: find_package(talus) -> talus::talus (the
# framework) and talus::intruder (the paper's module over it).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(talus_config_dir ${CMAKE_INSTALL_DATADIR}/cmake/talus)  # header-only: arch-independent

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/talus DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(TARGETS talus talus_intruder EXPORT talusTargets)
install(EXPORT talusTargets NAMESPACE talus:: DESTINATION ${talus_config_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/talusConfig.cmake.in
  ${PROJECT_BINARY_DIR}/talusConfig.cmake
  INSTALL_DESTINATION ${talus_config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/talusConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/talusConfig.cmake ${PROJECT_BINARY_DIR}/talusConfigVersion.cmake
  DESTINATION ${talus_config_dir})
