# A project that uses an installed qpath, as another project would (tests/install/check_install.sh).
cmake_minimum_required(VERSION 3.25)
project(qpath_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(qpath 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE qpath::qpath)
