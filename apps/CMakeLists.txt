# One thin main per tool: parse flags, call the library, write output.
add_executable(pathc pathc/main.cpp)
target_link_libraries(pathc PRIVATE qpath CLI11::CLI11)

# Tools of the other modules.
include(${CMAKE_CURRENT_SOURCE_DIR}/feasibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
