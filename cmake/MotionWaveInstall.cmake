# Install rules shared by the modules: each module's static library is exported as MotionWave::<component>, its
# public headers go to include/motionwave/<module>/ (impl/ folders stay internal), and the package files that
# find_package(MotionWave COMPONENTS ...) reads go to lib/cmake/MotionWave/ (docs/library.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MW_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/motionwave)
set(MW_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/MotionWave)

# mw_install_module(TARGET COMPONENT): call from the module's CMakeLists.txt, after add_library.
function(mw_install_module target component)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${component})
  add_library(MotionWave::${component} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${MW_INCLUDE_ROOT}>
                                              $<INSTALL_INTERFACE:${MW_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${target} EXPORT MotionWaveTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(RELATIVE_PATH module ${MW_INCLUDE_ROOT} ${CMAKE_CURRENT_SOURCE_DIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${MW_INSTALL_INCLUDEDIR}/${module}
          FILES_MATCHING PATTERN "*.h" PATTERN "impl" EXCLUDE)
  set_property(GLOBAL APPEND PROPERTY MW_INSTALLED_COMPONENTS ${component})
endfunction()

# mw_install_package(): call once, after every module.
function(mw_install_package)
  get_property(MW_INSTALLED_COMPONENTS GLOBAL PROPERTY MW_INSTALLED_COMPONENTS)
  install(EXPORT MotionWaveTargets NAMESPACE MotionWave:: DESTINATION ${MW_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/MotionWaveConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/MotionWaveConfig.cmake INSTALL_DESTINATION ${MW_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/MotionWaveConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/MotionWaveConfig.cmake ${PROJECT_BINARY_DIR}/MotionWaveConfigVersion.cmake
          DESTINATION ${MW_INSTALL_CMAKEDIR})
endfunction()
