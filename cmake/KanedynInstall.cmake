# cmake --install: the public headers, the library, the kanedyn program and a CMake package
# (find_package(kanedyn CONFIG) gives the target kanedyn::kanedyn).
include(CMakePackageConfigHelpers)

set(KANEDYN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kanedyn)

install(TARGETS kanedyn EXPORT kanedynTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS kanedyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/kanedyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# A shared library is found by the installed program relative to itself.
if(BUILD_SHARED_LIBS)
  file(RELATIVE_PATH KANEDYN_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(kanedyn_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${KANEDYN_BIN_TO_LIB}")
endif()

# The config file finds again what the exported target names: the PUBLIC dependencies always, the
# PRIVATE ones too when the library is static (the consumer links them).
get_target_property(KANEDYN_LIBRARY_TYPE kanedyn TYPE)

install(EXPORT kanedynTargets NAMESPACE kanedyn:: DESTINATION ${KANEDYN_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/kanedynConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/kanedynConfig.cmake
                              INSTALL_DESTINATION ${KANEDYN_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kanedynConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kanedynConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/kanedynConfigVersion.cmake
        DESTINATION ${KANEDYN_INSTALL_CMAKEDIR})
