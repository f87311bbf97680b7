# pathcheck (issue 3): feasibility, design velocity and speed profile of a path for a vehicle.
add_executable(pathcheck ${CMAKE_CURRENT_LIST_DIR}/pathcheck/main.cpp)
target_link_libraries(pathcheck PRIVATE qpath CLI11::CLI11)
