# A project that uses an installed tooluse the way a user's project does: header-only, and (when
# the package has it) through the compiled mode.
cmake_minimum_required(VERSION 3.25)
project(tooluse_consumer LANGUAGES C CXX)
find_package(tooluse 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tooluse::tooluse)
if(TARGET tooluse::compiled)
  add_executable(consumer_compiled compiled.cpp)
  target_link_libraries(consumer_compiled PRIVATE tooluse::compiled)
endif()
