find_package(CLI11 REQUIRED)

add_executable(tooluse_cli tooluse.cpp episode_commands.cpp)
set_target_properties(tooluse_cli PROPERTIES OUTPUT_NAME tooluse)
target_link_libraries(tooluse_cli PRIVATE ${TOOLUSE_PIPELINE_LIB} tooluse::mesh CLI11::CLI11 tooluse_build_flags)

add_executable(tooluse_demo demo.cpp)
target_link_libraries(tooluse_demo PRIVATE ${TOOLUSE_PIPELINE_LIB} CLI11::CLI11 tooluse_build_flags)

install(TARGETS tooluse_cli tooluse_demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
