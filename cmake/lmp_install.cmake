include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(lmp_cmake_dir ${CMAKE_INSTALL_DATADIR}/cmake/lmp)  # header-only: arch-independent

install(TARGETS lmp EXPORT lmpTargets FILE_SET HEADERS)
install(DIRECTORY include/lmp/ompl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lmp)  # with OMPL, see README
install(EXPORT lmpTargets NAMESPACE lmp:: DESTINATION ${lmp_cmake_dir})
configure_package_config_file(cmake/lmpConfig.cmake.in ${PROJECT_BINARY_DIR}/lmpConfig.cmake
                              INSTALL_DESTINATION ${lmp_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lmpConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/lmpConfig.cmake ${PROJECT_BINARY_DIR}/lmpConfigVersion.cmake
              cmake/lmp_dependencies.cmake
        DESTINATION ${lmp_cmake_dir})
if(TARGET lmp_cli)
  install(TARGETS lmp_cli RUNTIME)
endif()
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/lmp)
