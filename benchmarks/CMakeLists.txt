find_package(benchmark REQUIRED)
add_executable(bench_superquadric_fit superquadric_fit.bench.cpp)
target_link_libraries(bench_superquadric_fit PRIVATE tooluse::fit benchmark::benchmark tooluse_build_flags)
target_include_directories(bench_superquadric_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

find_package(orocos_kdl REQUIRED)   # the peer measured beside tooluse's kinematics
add_executable(bench_kinematics kinematics.bench.cpp)
target_link_libraries(bench_kinematics PRIVATE tooluse::kinematics ${orocos_kdl_LIBRARIES} benchmark::benchmark
                      tooluse_build_flags)
target_include_directories(bench_kinematics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)

find_package(ALGLIB REQUIRED)   # the peer measured beside tooluse's QP solver
add_executable(bench_control control.bench.cpp)
target_link_libraries(bench_control PRIVATE tooluse::kinematics ${ALGLIB_LIB} benchmark::benchmark tooluse_build_flags)
target_include_directories(bench_control PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bench_control SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIRS}/..)

add_executable(bench_sim sim.bench.cpp)
target_link_libraries(bench_sim PRIVATE tooluse::sim tooluse::kinematics benchmark::benchmark tooluse_build_flags)
target_include_directories(bench_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_perception perception.bench.cpp)
target_link_libraries(bench_perception PRIVATE ${TOOLUSE_PIPELINE_LIB} tooluse::mesh benchmark::benchmark tooluse_build_flags)

add_executable(bench_episode episode.bench.cpp)
target_link_libraries(bench_episode PRIVATE ${TOOLUSE_PIPELINE_LIB} tooluse::mesh benchmark::benchmark tooluse_build_flags)

find_package(mujoco REQUIRED)   # the peer measured beside Bullet on one grain scene
add_executable(bench_grains grains.bench.cpp)
target_link_libraries(bench_grains PRIVATE tooluse::sim mujoco::mujoco benchmark::benchmark tooluse_build_flags)
