# Installing the library for other projects (cmake --install build --prefix P):
#   P/lib*/libqpath.so.0.1.0 (or libqpath.a with -DBUILD_SHARED_LIBS=OFF), P/include/qpath/...,
#   P/lib*/cmake/qpath/ (find_package(qpath 0.1 REQUIRED) -> qpath::qpath), P/lib*/pkgconfig/qpath.pc.
# Everything is relative to P, so the installed tree can be moved.
include(CMakePackageConfigHelpers)

install(TARGETS qpath EXPORT qpathTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/qpath
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/qpath/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/qpath COMPONENT development)

set(QPATH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/qpath)
install(EXPORT qpathTargets NAMESPACE qpath:: DESTINATION ${QPATH_CMAKE_DIR}
        COMPONENT development)
# A static library needs its private dependencies at the consumer's link too.
if(BUILD_SHARED_LIBS)
  set(QPATH_STATIC_DEPENDENCIES "")
else()
  set(QPATH_STATIC_DEPENDENCIES [=[
find_dependency(yaml-cpp)
find_dependency(Ceres)
find_dependency(ZLIB)
find_dependency(Threads)
find_dependency(PkgConfig)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)]=])
endif()
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/qpathConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/qpathConfig.cmake
                              INSTALL_DESTINATION ${QPATH_CMAKE_DIR})
# 0.x releases make no promise across minor versions: find_package(qpath 0.1) takes 0.1.*.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/qpathConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qpathConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/qpathConfigVersion.cmake
        DESTINATION ${QPATH_CMAKE_DIR} COMPONENT development)

# pkg-config: the prefix from the .pc file's own place, so that a moved tree still works.
file(RELATIVE_PATH QPATH_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
file(RELATIVE_PATH QPATH_PC_LIBDIR ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_FULL_LIBDIR})
file(RELATIVE_PATH QPATH_PC_INCLUDEDIR ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_FULL_INCLUDEDIR})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/qpath.pc.in ${CMAKE_CURRENT_BINARY_DIR}/qpath.pc
               @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/qpath.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT development)
