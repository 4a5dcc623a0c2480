# `cmake --install build --prefix P`: headers under P/include/trocar, the libraries, the `trocar`
# command, the scenarios and assets under P/share/trocar, and the CMake package that a host finds
# with find_package(Trocar REQUIRED) (P/lib/cmake/Trocar). examples/embed is such a host.
include(CMakePackageConfigHelpers)
set(TROCAR_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Trocar)

install(EXPORT TrocarTargets NAMESPACE Trocar:: DESTINATION ${TROCAR_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/TrocarConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/TrocarConfig.cmake
                              INSTALL_DESTINATION ${TROCAR_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/TrocarConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/TrocarConfig.cmake ${PROJECT_BINARY_DIR}/TrocarConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/TrocarDeps.cmake
        DESTINATION ${TROCAR_CMAKE_INSTALL_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/assets
        DESTINATION ${CMAKE_INSTALL_DATADIR}/trocar)
