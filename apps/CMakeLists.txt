# One thin main per tool: parse flags, call the library, write output.
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)   # line editing in pathc -i

add_executable(pathc pathc/main.cpp pathc/interactive.cpp pathc/watch.cpp)
target_link_libraries(pathc PRIVATE qpath CLI11::CLI11 PkgConfig::LIBEDIT)
target_compile_definitions(pathc PRIVATE QPATH_SHARE_DIR="${PROJECT_SOURCE_DIR}/share")

# Tools of the other modules.
include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
# Man pages and bash completion of the tools (after the tools: it runs them).
include(${CMAKE_CURRENT_SOURCE_DIR}/docs.cmake)
