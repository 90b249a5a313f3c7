find_package(CLI11 REQUIRED)

# `tooluse --version` names the commit it was built from, so a sweep's record can say what ran.
set(build_commit_header ${CMAKE_CURRENT_BINARY_DIR}/generated/tooluse_build_commit.hpp)
add_custom_target(tooluse_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${build_commit_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${build_commit_header}
  COMMENT "Recording the build's commit")

add_executable(tooluse_cli tooluse.cpp episode_commands.cpp)
set_target_properties(tooluse_cli PROPERTIES OUTPUT_NAME tooluse)
target_link_libraries(tooluse_cli PRIVATE ${TOOLUSE_PIPELINE_LIB} tooluse::mesh CLI11::CLI11 tooluse_build_flags)
target_include_directories(tooluse_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tooluse_cli tooluse_build_commit)

add_executable(tooluse_demo demo.cpp)
target_link_libraries(tooluse_demo PRIVATE ${TOOLUSE_PIPELINE_LIB} CLI11::CLI11 tooluse_build_flags)

install(TARGETS tooluse_cli tooluse_demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
