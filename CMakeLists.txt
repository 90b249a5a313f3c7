cmake_minimum_required(VERSION 3.25)
project(tooluse VERSION 0.1.0 LANGUAGES C CXX)  # C: PCL's VTK config asks for MPI C

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(TOOLUSE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(TOOLUSE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
option(TOOLUSE_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(TOOLUSE_BUILD_APPS "Build the tooluse command-line program and the demo" ${PROJECT_IS_TOP_LEVEL})
option(TOOLUSE_BUILD_COMPILED "Build tooluse::compiled: the perception pipeline and the bundled episodes compiled once (header-only use needs none of it)" ON)
option(TOOLUSE_SANITIZE "Build the project's own binaries with ASan + UBSan" OFF)
option(TOOLUSE_FUZZ "Build the libFuzzer targets of tests/fuzz and register their bounded runs as tests (clang)" OFF)
set(TOOLUSE_ASSETS_DIR "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH
    "Folder with the PR2 URDF and the YCB objects; tests that need it register only when it exists")
if(DEFINED ENV{TOOLUSE_ASSETS_DIR} AND NOT TOOLUSE_ASSETS_DIR_FROM_ENV_DONE)
  set(TOOLUSE_ASSETS_DIR "$ENV{TOOLUSE_ASSETS_DIR}" CACHE PATH "" FORCE)
  set(TOOLUSE_ASSETS_DIR_FROM_ENV_DONE ON CACHE INTERNAL "")
endif()
get_filename_component(TOOLUSE_ASSETS_DIR "${TOOLUSE_ASSETS_DIR}" ABSOLUTE)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(tooluseDependencies)   # the same file the installed config uses
tooluse_find_dependencies(core fit perception kinematics sim mesh io)

# ---------------------------------------------------------------------------------------------
# The library: header-only INTERFACE targets, one per component, plus the umbrella.
# Each component names only the dependencies its headers include.
set(tooluse_components core fit perception kinematics sim mesh io skills episode)
add_library(tooluse_core INTERFACE)
target_include_directories(tooluse_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tooluse_core INTERFACE cxx_std_20)
target_link_libraries(tooluse_core INTERFACE Eigen3::Eigen)

add_library(tooluse_fit INTERFACE)
target_link_libraries(tooluse_fit INTERFACE tooluse_core Ceres::ceres)

add_library(tooluse_perception INTERFACE)
target_link_libraries(tooluse_perception INTERFACE tooluse_fit nanoflann::nanoflann ${TOOLUSE_PCL_TARGETS})
# Debian's PCL is built as C++14, where Eigen gives PCL's types their own operator new/delete.
# PCL objects are created on one side of the library boundary and destroyed on the other, so
# code including PCL must make the same choice or the two halves of an allocation differ.
target_compile_definitions(tooluse_perception INTERFACE EIGEN_HAS_CXX17_OVERALIGN=0)

add_library(tooluse_kinematics INTERFACE)
target_link_libraries(tooluse_kinematics INTERFACE tooluse_core urdfdom::urdfdom_model)

add_library(tooluse_sim INTERFACE)
target_link_libraries(tooluse_sim INTERFACE tooluse_core PkgConfig::BULLET)

# Skills: phases of constraints over the kinematic chain, built from perception's features.
add_library(tooluse_skills INTERFACE)
target_link_libraries(tooluse_skills INTERFACE tooluse_perception tooluse_kinematics)

add_library(tooluse_mesh INTERFACE)
target_link_libraries(tooluse_mesh INTERFACE tooluse_core assimp::assimp)

add_library(tooluse_io INTERFACE)
target_link_libraries(tooluse_io INTERFACE tooluse_core nlohmann_json::nlohmann_json PkgConfig::STB PkgConfig::CAIRO)

# Episodes: the only component that knows skills, perception and the simulation together; its
# results as JSON and pictures.
add_library(tooluse_episode INTERFACE)
target_link_libraries(tooluse_episode INTERFACE tooluse_skills tooluse_sim tooluse_io)

# The compiled mode (core/compiled.hpp): the heaviest entry points built once, for programs that
# would otherwise compile them in every translation unit. Its users get TOOLUSE_COMPILED.
if(TOOLUSE_BUILD_COMPILED)
  add_library(tooluse_compiled STATIC src/fit.cpp src/perception.cpp src/episode.cpp src/episode_scrape.cpp src/episode_scoop.cpp src/episode_cut.cpp)
  target_link_libraries(tooluse_compiled PUBLIC tooluse_episode)
  target_compile_definitions(tooluse_compiled PUBLIC TOOLUSE_COMPILED)
  set_target_properties(tooluse_compiled PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME compiled)
  add_library(tooluse::compiled ALIAS tooluse_compiled)
endif()

add_library(tooluse_tooluse INTERFACE)
foreach(c IN LISTS tooluse_components)
  set_target_properties(tooluse_${c} PROPERTIES EXPORT_NAME ${c})
  add_library(tooluse::${c} ALIAS tooluse_${c})
  target_link_libraries(tooluse_tooluse INTERFACE tooluse_${c})
endforeach()
set_target_properties(tooluse_tooluse PROPERTIES EXPORT_NAME tooluse)
add_library(tooluse::tooluse ALIAS tooluse_tooluse)

# ---------------------------------------------------------------------------------------------
# Flags for the project's own binaries only (never through the exported interface).
add_library(tooluse_build_flags INTERFACE)
target_compile_options(tooluse_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wno-deprecated-declarations)
if(TOOLUSE_SANITIZE)
  # object-size is left out: ASan already catches every access outside an object, and that
  # check alone cost 12 % of the sanitizer build (404 s against 354 s on two cores).
  target_compile_options(tooluse_build_flags INTERFACE -fsanitize=address,undefined -fno-sanitize=object-size
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tooluse_build_flags INTERFACE -fsanitize=address,undefined)
  # Under ASan Eigen stops trusting malloc's 16-byte alignment and offsets its pointers, while
  # the uninstrumented Debian libraries free Eigen-aligned memory with plain free().
  target_compile_definitions(tooluse_build_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# x86-64-v2 (SSE4.2, POPCNT) where the building machine has it: Eigen's vectorised exp then
# rounds with one instruction, and the superellipsoid residual takes 20 % less time than on the
# SSE2 baseline, with bit-identical results. Unlike AVX (which -march=native brings), it keeps
# Eigen's 16-byte alignment, the same as Debian's prebuilt PCL and Ceres.
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS -march=x86-64-v2)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"sse4.2\") && __builtin_cpu_supports(\"popcnt\") ? 0 : 1; }"
                      TOOLUSE_HOST_HAS_X86_64_V2)
unset(CMAKE_REQUIRED_FLAGS)
option(TOOLUSE_X86_64_V2 "Build the project's own binaries and tooluse::compiled for x86-64-v2" ${TOOLUSE_HOST_HAS_X86_64_V2})
if(TOOLUSE_X86_64_V2)
  target_compile_options(tooluse_build_flags INTERFACE -march=x86-64-v2)
endif()
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=lld TOOLUSE_HAVE_LLD)
if(TOOLUSE_HAVE_LLD)
  target_link_options(tooluse_build_flags INTERFACE -fuse-ld=lld)
endif()
# Only the shared libraries a binary calls are loaded: a test of the fit does not start PCL.
target_link_options(tooluse_build_flags INTERFACE LINKER:--as-needed)
target_compile_definitions(tooluse_build_flags INTERFACE
  TOOLUSE_ASSETS_DIR="${TOOLUSE_ASSETS_DIR}" TOOLUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET tooluse_compiled)  # the flags, not a link to tooluse_build_flags: that is not exported
  target_compile_options(tooluse_compiled PRIVATE $<TARGET_PROPERTY:tooluse_build_flags,INTERFACE_COMPILE_OPTIONS>)
  target_compile_definitions(tooluse_compiled PRIVATE $<TARGET_PROPERTY:tooluse_build_flags,INTERFACE_COMPILE_DEFINITIONS>)
endif()
# The target the project's own programs, tests and examples take the pipeline and the episodes
# from: the compiled mode when it is built.
if(TOOLUSE_BUILD_COMPILED)
  set(TOOLUSE_PIPELINE_LIB tooluse::compiled)
else()
  set(TOOLUSE_PIPELINE_LIB tooluse::episode)
endif()

if(TOOLUSE_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(TOOLUSE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TOOLUSE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(TOOLUSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---------------------------------------------------------------------------------------------
# Install: headers, the exported targets, the config with one find_dependency block a component.
install(DIRECTORY include/tooluse DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(tooluse_installed_targets tooluse_tooluse tooluse_core tooluse_fit tooluse_perception tooluse_kinematics
    tooluse_sim tooluse_mesh tooluse_io tooluse_skills tooluse_episode)
set(TOOLUSE_COMPILED_COMPONENT "")
if(TARGET tooluse_compiled)
  list(APPEND tooluse_installed_targets tooluse_compiled)
  set(TOOLUSE_COMPILED_COMPONENT compiled)
endif()
install(TARGETS ${tooluse_installed_targets} EXPORT tooluseTargets)
set(tooluse_cmake_dir ${CMAKE_INSTALL_DATADIR}/cmake/tooluse)
install(EXPORT tooluseTargets NAMESPACE tooluse:: DESTINATION ${tooluse_cmake_dir})
configure_package_config_file(cmake/tooluseConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tooluseConfig.cmake INSTALL_DESTINATION ${tooluse_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tooluseConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/tooluseConfig.cmake ${PROJECT_BINARY_DIR}/tooluseConfigVersion.cmake
        cmake/tooluseDependencies.cmake DESTINATION ${tooluse_cmake_dir})
