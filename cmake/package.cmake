# The CMake package: `find_package(dualpeg CONFIG REQUIRED)` in a downstream
# project gives the imported targets dualpeg::model, dualpeg::solvers,
# dualpeg::verify and dualpeg::io (static libraries; their dependencies are found again by
# dualpegConfig.cmake), installed under lib/cmake/dualpeg.
include(CMakePackageConfigHelpers)
set(DUALPEG_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dualpeg)

install(EXPORT dualpegTargets NAMESPACE dualpeg:: DESTINATION ${DUALPEG_CMAKE_INSTALL_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dualpegConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dualpegConfig.cmake INSTALL_DESTINATION ${DUALPEG_CMAKE_INSTALL_DIR}
  PATH_VARS DUALPEG_DATA_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dualpegConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dualpegConfig.cmake ${PROJECT_BINARY_DIR}/dualpegConfigVersion.cmake
  DESTINATION ${DUALPEG_CMAKE_INSTALL_DIR})
