# A project that uses an installed tooluse the way a user's project does.
cmake_minimum_required(VERSION 3.25)
project(tooluse_consumer LANGUAGES C CXX)
find_package(tooluse 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tooluse::tooluse)
