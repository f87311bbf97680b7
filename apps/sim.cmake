# pathsim: closed-loop flight along a path (NDI trajectory control with pseudo control hedging).
add_executable(pathsim ${CMAKE_CURRENT_LIST_DIR}/pathsim/main.cpp
                       ${CMAKE_CURRENT_LIST_DIR}/pathsim/sweep_command.cpp)
target_link_libraries(pathsim PRIVATE qpath CLI11::CLI11)
