# Tests of the feasibility module (issue 3).
qpath_test(test_vehicle_yaml ${CMAKE_CURRENT_LIST_DIR}/test_vehicle_yaml.cpp)
qpath_test(test_design_velocity ${CMAKE_CURRENT_LIST_DIR}/test_design_velocity.cpp)
qpath_test(test_feasibility ${CMAKE_CURRENT_LIST_DIR}/test_feasibility.cpp)
qpath_test(test_curvature_fit ${CMAKE_CURRENT_LIST_DIR}/test_curvature_fit.cpp)
qpath_test(test_pathcheck_cli ${CMAKE_CURRENT_LIST_DIR}/test_pathcheck_cli.cpp)
qpath_test(test_feasibility_mcap test_feasibility_mcap.cpp)
# Its MCAP reader (mcap_test_reader.hpp) checks CRCs and decompresses itself.
target_link_libraries(test_feasibility_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
