# Tests of the MCAP writer (issue 5).
qpath_test(test_mcap_writer test_mcap_writer.cpp)
# The test's own reader decompresses and checks CRCs itself.
target_link_libraries(test_mcap_writer PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
# The pathsim log as MCAP against its CSV, and pathsim's --format (runs the built pathsim).
qpath_test(test_sim_mcap test_sim_mcap.cpp)
target_link_libraries(test_sim_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
add_dependencies(test_sim_mcap pathsim)

# The independent check: mcap_fixtures writes MCAP files (three compressions, empty logs, the
# race track path) with an .expect.json each; check_mcap.mjs reads them with the official
# TypeScript reader (@mcap/core) under Node.js. Missing node or npm packages fail the test: run
# share/setup/install-node-deps.sh.
add_executable(mcap_fixtures mcap_fixtures.cpp)
target_link_libraries(mcap_fixtures PRIVATE qpath)
target_compile_definitions(mcap_fixtures PRIVATE QPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(QPATH_MCAP_CHECK_DIR ${CMAKE_CURRENT_BINARY_DIR}/mcap_check)
add_test(NAME mcap_fixtures_write COMMAND mcap_fixtures ${QPATH_MCAP_CHECK_DIR})
set_tests_properties(mcap_fixtures_write PROPERTIES FIXTURES_SETUP qpath_mcap_files)

find_program(QPATH_NODE node)
if(QPATH_NODE)
  add_test(NAME mcap_node_check
           COMMAND ${QPATH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_check/check_mcap.mjs
                   ${QPATH_MCAP_CHECK_DIR})
else()
  add_test(NAME mcap_node_check
           COMMAND sh -c "echo 'mcap_node_check: node not found; run share/setup/install-node-deps.sh' >&2; exit 1")
endif()
set_tests_properties(mcap_node_check PROPERTIES FIXTURES_REQUIRED qpath_mcap_files)
