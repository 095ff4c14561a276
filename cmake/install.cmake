# What `cmake --install build [--prefix P]` puts in P:
#   lib/libspmtwin_kin.a                 spmtwin::kinematics (Eigen only)
#   lib/libspmtwin_mjcf.a, libspmtwin_sim.a   spmtwin::sim (MuJoCo) and its model generator
#   lib/spmtwin/libspmtwin_render.so     the rendering module spmtwin loads on demand
#   include/spmtwin/src/...              the kinematics' headers (#include "src/fkm/fkm_solver.h")
#   include/spmtwin/sim/...              the twin's headers; sim/controller.h is the plugin API
#   bin/spmtwin                          the command line
#   share/spmtwin/models, scenarios, sweeps, docs
#   lib/cmake/spmtwin/spmtwinConfig.cmake (+ version and targets files)
# Consumers: find_package(spmtwin REQUIRED) then spmtwin::kinematics, spmtwin::sim or
# spmtwin::plugin_api (headers for a controller plugin; links only MuJoCo).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SPMTWIN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/spmtwin)
set(spmtwin_exported spmtwin_kin)
if(SPMTWIN_WITH_MUJOCO)
  list(APPEND spmtwin_exported spmtwin_mjcf spmtwin_sim spmtwin_plugin_api)
endif()
install(TARGETS ${spmtwin_exported} EXPORT spmtwinTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spmtwin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spmtwin/src
        FILES_MATCHING PATTERN "*.h")
if(SPMTWIN_WITH_MUJOCO)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spmtwin/sim
          FILES_MATCHING PATTERN "*.h" PATTERN "scenarios" EXCLUDE)
  install(TARGETS spmtwin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS spmtwin_render LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/spmtwin)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/spmtwin/models)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/scenarios/
          DESTINATION ${CMAKE_INSTALL_DATADIR}/spmtwin/sim/scenarios)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/sweeps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/spmtwin/sweeps)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/spmtwin/docs)

install(EXPORT spmtwinTargets NAMESPACE spmtwin:: DESTINATION ${SPMTWIN_CMAKE_DIR})
set(SPMTWIN_WITH_MUJOCO_VALUE ${SPMTWIN_WITH_MUJOCO})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/spmtwinConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/spmtwinConfig.cmake
                              INSTALL_DESTINATION ${SPMTWIN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/spmtwinConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/spmtwinConfig.cmake ${PROJECT_BINARY_DIR}/spmtwinConfigVersion.cmake
        DESTINATION ${SPMTWIN_CMAKE_DIR})
