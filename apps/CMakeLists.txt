# One thin main per tool: parse flags, call the library, write output.
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)   # line editing in pathc -i

add_executable(pathc pathc/main.cpp pathc/interactive.cpp pathc/watch.cpp)
target_link_libraries(pathc PRIVATE qpath CLI11::CLI11 PkgConfig::LIBEDIT)

# Tools of the other modules.
include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)

# Where the tools find share/ (plot scripts; apps/common/share_dir.hpp): QPATH_SHARE_DIR in the
# environment, else share/qpath next to an installed tool, else this checkout's share/.
file(RELATIVE_PATH QPATH_BIN_TO_SHARE ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/qpath)
foreach(tool pathc pathcheck pathsim)
  target_compile_definitions(${tool} PRIVATE QPATH_SOURCE_SHARE_DIR="${PROJECT_SOURCE_DIR}/share"
                                             QPATH_INSTALLED_SHARE_DIR="${QPATH_BIN_TO_SHARE}")
endforeach()

# cmake --install: the tools, and share/qpath with what they and their users read.
install(TARGETS pathc pathcheck pathsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/share/doc ${PROJECT_SOURCE_DIR}/share/vehicles
        DESTINATION ${CMAKE_INSTALL_DATADIR}/qpath COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/share/plot ${PROJECT_SOURCE_DIR}/share/python
                  ${PROJECT_SOURCE_DIR}/share/cluster
        DESTINATION ${CMAKE_INSTALL_DATADIR}/qpath COMPONENT runtime USE_SOURCE_PERMISSIONS)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/paths DESTINATION ${CMAKE_INSTALL_DATADIR}/qpath
        COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/qpath
        COMPONENT runtime)


# Man pages and bash completion of the tools (after the tools: it runs them).
include(${CMAKE_CURRENT_SOURCE_DIR}/docs.cmake)
