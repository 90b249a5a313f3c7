find_package(Catch2 2 REQUIRED)
include(Catch)

# A test binary marked PCH precompiles the library and system headers its files include, once:
# clang then also instantiates their templates once (CMake's PCH_INSTANTIATE_TEMPLATES), where
# most of a test file's compile time goes. Measured on test_episode's five files: 80 s of
# compiling without, 64 s with; test binaries of two or three light files took longer with it.
# Catch is left out: the files #undef glog's CHECK (tests/pch_prelude.hpp does it for the
# precompiled part) before they include it.
option(TOOLUSE_TEST_PCH "Precompile the headers of the test binaries marked PCH" ON)
function(tooluse_test_precompiled_headers target)
  if(NOT TOOLUSE_TEST_PCH)
    return()
  endif()
  set(headers "")
  foreach(source IN LISTS ARGN)
    file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/${source}" includes REGEX "^#include [<\"]")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include [<\"]([^>\"]+)[>\"].*" "\\1" header "${line}")
      if(NOT header MATCHES "^catch2/" AND (line MATCHES "^#include <" OR header MATCHES "^tooluse/"))
        list(APPEND headers "<${header}>")
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES headers)
  target_precompile_headers(${target} PRIVATE ${headers} "${CMAKE_CURRENT_SOURCE_DIR}/pch_prelude.hpp")
endfunction()

# tooluse_add_test(NAME name SOURCES ... LINK ... [ASSETS] [PCH])
# One Catch2 binary; its cases are registered with ctest one by one. ASSETS: registered only when
# TOOLUSE_ASSETS_DIR exists. PCH: its files' includes precompiled (above).
function(tooluse_add_test)
  cmake_parse_arguments(ARG "ASSETS;PCH" "NAME" "SOURCES;LINK" ${ARGN})
  if(ARG_ASSETS AND NOT EXISTS "${TOOLUSE_ASSETS_DIR}")
    message(STATUS "tooluse: ${ARG_NAME} not registered: no assets at ${TOOLUSE_ASSETS_DIR}")
    return()
  endif()
  # The sanitizer stage leaves out the asset tests (the same parsers and pipelines on real files),
  # the recovery statistics (the fitter's code, on more shapes), both because CI's time is bounded,
  # and the allocation count, whose own global operator new takes the place of ASan's.
  if(TOOLUSE_SANITIZE AND (ARG_ASSETS OR ARG_NAME MATCHES "^test_(superquadric_recovery|control_no_allocation)$"))
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK} Catch2::Catch2WithMain tooluse_build_flags)
  target_include_directories(${ARG_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(ARG_PCH)
    tooluse_test_precompiled_headers(${ARG_NAME} ${ARG_SOURCES})
  endif()
  # Cases tagged [heavy] take minutes under the sanitizers (the thin-blade fit: 7 s in Release,
  # 694 s under ASan + UBSan) and run in the Release stage only.
  if(TOOLUSE_SANITIZE)
    catch_discover_tests(${ARG_NAME} TEST_SPEC "~[heavy]" TEST_PREFIX "${ARG_NAME}:" PROPERTIES TIMEOUT 900)
  else()
    catch_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}:" PROPERTIES TIMEOUT 900)
  endif()
endfunction()

tooluse_add_test(NAME test_core SOURCES core/math.test.cpp core/random.test.cpp core/statistics.test.cpp geometry/pca.test.cpp
                 geometry/frames.test.cpp
                 geometry/mesh.test.cpp geometry/pool.test.cpp LINK tooluse::core Ceres::ceres)
tooluse_add_test(NAME test_superquadric_shapes SOURCES superquadric/shapes.test.cpp superquadric/sampling.test.cpp
                 superquadric/residuals.test.cpp superquadric/estimator.test.cpp LINK tooluse::fit)
tooluse_add_test(NAME test_superquadric_fit SOURCES superquadric/fit.test.cpp LINK ${TOOLUSE_PIPELINE_LIB})
tooluse_add_test(NAME test_superquadric_recovery SOURCES superquadric/recovery.test.cpp LINK ${TOOLUSE_PIPELINE_LIB})
tooluse_add_test(NAME test_io SOURCES io/picture.test.cpp io/fit_json.test.cpp LINK tooluse::io tooluse::fit)
tooluse_add_test(NAME test_perception_io SOURCES perception/cloud_io.test.cpp LINK tooluse::perception)
tooluse_add_test(NAME test_perception_geometry SOURCES perception/geometry.test.cpp perception/block.test.cpp perception/corpus.test.cpp LINK tooluse::core)
tooluse_add_test(NAME test_perception_tools SOURCES perception/tool_features.test.cpp LINK ${TOOLUSE_PIPELINE_LIB})
tooluse_add_test(NAME test_perception_containers SOURCES perception/container_features.test.cpp LINK ${TOOLUSE_PIPELINE_LIB})
tooluse_add_test(NAME test_perception_assets SOURCES perception/ycb.test.cpp LINK ${TOOLUSE_PIPELINE_LIB} tooluse::mesh ASSETS)
tooluse_add_test(NAME test_episode SOURCES episode/episode.test.cpp episode/outputs.test.cpp episode/robot.test.cpp episode/perception_check.test.cpp
                 episode/scenes.test.cpp LINK ${TOOLUSE_PIPELINE_LIB} PCH)
if(NOT TOOLUSE_SANITIZE)  # test_episode covers the same code under the sanitizers; these add heavier meshes and scenes
  tooluse_add_test(NAME test_episode_scenes SOURCES episode/scene_episodes.test.cpp LINK ${TOOLUSE_PIPELINE_LIB})
  tooluse_add_test(NAME test_episode_assets SOURCES episode/ycb_episodes.test.cpp episode/real_pr2_setup.test.cpp LINK ${TOOLUSE_PIPELINE_LIB} tooluse::mesh ASSETS)
endif()

# Kinematics against KDL (a test-only oracle) and the expression language against finite
# differences and ceres::Jet.
find_package(orocos_kdl REQUIRED)
tooluse_add_test(NAME test_kinematics SOURCES kinematics/chain.test.cpp kinematics/urdf.test.cpp
                 LINK tooluse::kinematics Ceres::ceres ${orocos_kdl_LIBRARIES})
tooluse_add_test(NAME test_kinematics_assets SOURCES kinematics/real_pr2.test.cpp
                 LINK tooluse::kinematics ${orocos_kdl_LIBRARIES} ASSETS)
tooluse_add_test(NAME test_expr SOURCES expr/expr.test.cpp LINK tooluse::kinematics Ceres::ceres)

tooluse_add_test(NAME test_control_qp SOURCES control/qp.test.cpp LINK tooluse::core)
tooluse_add_test(NAME test_control SOURCES control/controller.test.cpp LINK tooluse::kinematics)
tooluse_add_test(NAME test_control_no_allocation SOURCES control/no_allocation.test.cpp LINK tooluse::kinematics)

tooluse_add_test(NAME test_sim SOURCES sim/sim.test.cpp LINK tooluse::sim tooluse::kinematics)
tooluse_add_test(NAME test_sim_assets SOURCES sim/real_pr2.test.cpp LINK tooluse::sim tooluse::kinematics tooluse::mesh ASSETS)

# Compile-time and packaging checks do not depend on the sanitizers: the sanitizer build skips them.
if(NOT TOOLUSE_SANITIZE)
# Misused expressions fail to compile with a message that says what was expected.
add_executable(tooluse_expr_misuse EXCLUDE_FROM_ALL expr/misuse/scalar_plus_vector.cpp)
target_link_libraries(tooluse_expr_misuse PRIVATE tooluse::kinematics)
add_test(NAME expr_misuse_is_explained
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target tooluse_expr_misuse)
set_tests_properties(expr_misuse_is_explained PROPERTIES LABELS "build" TIMEOUT 600
  PASS_REGULAR_EXPRESSION "adds two expressions with the same number of rows")
# A task type missing a required member is refused at compile time by the EpisodeTask concept.
add_executable(tooluse_task_misuse EXCLUDE_FROM_ALL episode/misuse/incomplete_task.cpp)
target_link_libraries(tooluse_task_misuse PRIVATE ${TOOLUSE_PIPELINE_LIB})
add_test(NAME incomplete_task_is_refused
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target tooluse_task_misuse)
set_tests_properties(incomplete_task_is_refused PROPERTIES LABELS "build" TIMEOUT 600 PASS_REGULAR_EXPRESSION "EpisodeTask<")
endif()

# A task written outside the library runs end to end and succeeds by its own metric.
if(TARGET 08_pour)
  add_test(NAME example_pour_succeeds COMMAND 08_pour WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_pour_succeeds PROPERTIES TIMEOUT 900)
endif()

tooluse_add_test(NAME test_reader_regressions SOURCES fuzz/regressions.test.cpp LINK tooluse::episode tooluse::mesh)

# Every reader and parser under libFuzzer, for a bounded time each (tests/fuzz/CMakeLists.txt).
if(TOOLUSE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The command-line program, run as a user runs it.
if(TARGET tooluse_cli)
  tooluse_add_test(NAME test_cli SOURCES apps/cli.test.cpp LINK tooluse::fit tooluse::io)
  target_compile_definitions(test_cli PRIVATE TOOLUSE_CLI="$<TARGET_FILE:tooluse_cli>")
  add_dependencies(test_cli tooluse_cli)
  # A sweep as users run one on a workstation: shards under GNU parallel, merged, reported.
  find_program(TOOLUSE_GNU_PARALLEL parallel)
  if(TOOLUSE_GNU_PARALLEL)
    add_test(NAME sweep_under_gnu_parallel
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/sweep_parallel.sh $<TARGET_FILE:tooluse_cli> ${CMAKE_CURRENT_BINARY_DIR}/sweep)
    set_tests_properties(sweep_under_gnu_parallel PROPERTIES TIMEOUT 900 PASS_REGULAR_EXPRESSION "sweep under GNU parallel: ok")
  else()
    message(STATUS "tooluse: sweep_under_gnu_parallel not registered: GNU parallel not found")
  endif()
endif()

if(NOT TOOLUSE_SANITIZE)
# Every public header compiles on its own against its own component's target only (so that a
# dependency its component does not name shows): one generated translation unit per header, one
# object library per component. They compile in the compiled mode (TOOLUSE_COMPILED), where a
# header that declares entry points does not pull in their definitions, so a header that leans on
# what a definition happens to include fails here. Each `*-inl.hpp` (the definitions, which
# header-only use appends to its header) is checked on its own, header-only.
file(GLOB_RECURSE tooluse_public_headers RELATIVE "${PROJECT_SOURCE_DIR}/include"
     CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/tooluse/*.hpp")
function(tooluse_header_component header out)
  if(header MATCHES "^tooluse/episode/")
    set(c episode)
  elseif(header MATCHES "^tooluse/skills/")
    set(c skills)
  elseif(header MATCHES "^tooluse/sim/")
    set(c sim)
  elseif(header MATCHES "^tooluse/perception/")
    set(c perception)
  elseif(header MATCHES "^tooluse/io/features_")
    set(c io_perception)  # perception's features as JSON and pictures: io and perception together
  elseif(header MATCHES "^tooluse/io/")
    set(c io)
  elseif(header MATCHES "^tooluse/kinematics/")
    set(c kinematics)
  elseif(header MATCHES "^tooluse/superquadric/fit(-inl)?[.]hpp$")
    set(c fit)
  elseif(header STREQUAL "tooluse/geometry/mesh_io.hpp")
    set(c mesh)
  else()
    set(c core)
  endif()
  set(${out} ${c} PARENT_SCOPE)
endfunction()
set(header_groups "")
foreach(header IN LISTS tooluse_public_headers)
  string(MAKE_C_IDENTIFIER "${header}" id)
  set(tu "${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp")
  file(CONFIGURE OUTPUT "${tu}" CONTENT "#include <${header}>\n#include <${header}>  // and twice: include guards\n")
  tooluse_header_component("${header}" group)
  if(header MATCHES "-inl[.]hpp$")
    set(group ${group}_definitions)  # header-only, as users get them: inline, compiled at no cost
  endif()
  list(APPEND header_sources_${group} "${tu}")
  list(APPEND header_groups ${group})
endforeach()
list(REMOVE_DUPLICATES header_groups)
set(header_check_targets "")
foreach(group IN LISTS header_groups)
  # Built by the test below, not by the build: a header change recompiles what uses it, and the
  # check itself waits for ctest.
  add_library(tooluse_header_check_${group} OBJECT EXCLUDE_FROM_ALL ${header_sources_${group}})
  string(REGEX REPLACE "_definitions$" "" component ${group})
  if(component STREQUAL "io_perception")
    target_link_libraries(tooluse_header_check_${group} PRIVATE tooluse::io tooluse::perception tooluse_build_flags)
  else()
    target_link_libraries(tooluse_header_check_${group} PRIVATE tooluse::${component} tooluse_build_flags)
  endif()
  if(NOT group MATCHES "_definitions$")
    target_compile_definitions(tooluse_header_check_${group} PRIVATE TOOLUSE_COMPILED)
  endif()
  list(APPEND header_check_targets tooluse_header_check_${group})
endforeach()
add_custom_target(tooluse_header_check)
add_dependencies(tooluse_header_check ${header_check_targets})
list(LENGTH tooluse_public_headers header_count)
add_test(NAME headers_compile_alone
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target tooluse_header_check)
set_tests_properties(headers_compile_alone PROPERTIES LABELS "build" TIMEOUT 900)
message(STATUS "tooluse: header check covers ${header_count} public headers, each against its component")

# The installed package works for a consumer: install into a staging prefix, then configure,
# build and run tests/consumer against it, with the system's default compiler as a user's project
# would have it (g++ on Debian), whatever compiler built the tests.
find_program(TOOLUSE_CONSUMER_CXX NAMES c++ g++ DOC "the compiler tests/consumer is built with")
if(NOT TOOLUSE_CONSUMER_CXX)
  set(TOOLUSE_CONSUMER_CXX ${CMAKE_CXX_COMPILER})
endif()
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DCXX=${TOOLUSE_CONSUMER_CXX} -DCOMPILED=${TOOLUSE_BUILD_COMPILED}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES LABELS "install" TIMEOUT 900)
endif()
