# pathsim: components, closed-loop behaviour (the paper's results), vertical loops, command line.
qpath_test(test_sim_components ${CMAKE_CURRENT_LIST_DIR}/test_sim_components.cpp)
qpath_test(test_sim_closed_loop ${CMAKE_CURRENT_LIST_DIR}/test_sim_closed_loop.cpp)
qpath_test(test_sim_loop ${CMAKE_CURRENT_LIST_DIR}/test_sim_loop.cpp)
qpath_test(test_simulator ${CMAKE_CURRENT_LIST_DIR}/test_simulator.cpp)
qpath_test(test_sim_cli ${CMAKE_CURRENT_LIST_DIR}/test_sim_cli.cpp)
qpath_test(test_trajectory ${CMAKE_CURRENT_LIST_DIR}/test_trajectory.cpp)
qpath_test(test_sweep ${CMAKE_CURRENT_LIST_DIR}/test_sweep.cpp)
qpath_test(test_sweep_cli ${CMAKE_CURRENT_LIST_DIR}/test_sweep_cli.cpp)
