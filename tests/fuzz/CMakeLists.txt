# libFuzzer targets, one per reader and parser the library exposes (docs/building.md, "Fuzzing").
# Built with clang only (-fsanitize=fuzzer), with ASan + UBSan: in the sanitizer build they take
# its flags, elsewhere they add them. Each registers one ctest that first replays the inputs kept
# under regressions/NAME/ (each once found a bug) and then fuzzes for TOOLUSE_FUZZ_SECONDS from
# the seeds under corpus/NAME/; any crash, leak, sanitizer report, uncaught exception, slow input
# or allocation past the limits fails it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TOOLUSE_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
endif()
set(TOOLUSE_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz test runs for under ctest")

function(tooluse_add_fuzzer name source)
  cmake_parse_arguments(ARG "NO_TEST" "EXTENSION" "LINK" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} tooluse_build_flags)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(NOT TOOLUSE_SANITIZE)
    target_compile_options(${name} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${name} PRIVATE -fsanitize=address,undefined)
    target_compile_definitions(${name} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  if(ARG_EXTENSION)
    target_compile_definitions(${name} PRIVATE FUZZ_EXTENSION="${ARG_EXTENSION}")
  endif()
  if(ARG_NO_TEST)
    return()
  endif()
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${CMAKE_CURRENT_SOURCE_DIR} ${name}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${TOOLUSE_FUZZ_SECONDS})
  set_tests_properties(${name} PROPERTIES LABELS "fuzz" TIMEOUT 600 PASS_REGULAR_EXPRESSION "fuzz ${name}: ok")
endfunction()

tooluse_add_fuzzer(fuzz_cloud_ply fuzz_cloud.cpp EXTENSION .ply LINK tooluse::perception)
tooluse_add_fuzzer(fuzz_cloud_pcd fuzz_cloud.cpp EXTENSION .pcd LINK tooluse::perception)
tooluse_add_fuzzer(fuzz_cloud_xyz fuzz_cloud.cpp EXTENSION .xyz LINK tooluse::perception)
foreach(format obj stl ply)
  tooluse_add_fuzzer(fuzz_mesh_${format} fuzz_mesh.cpp EXTENSION .${format} LINK tooluse::mesh)
endforeach()
# Built, not a test: Assimp 5.2's COLLADA reader crashes on malformed files (the reproducer is
# under findings/fuzz_mesh_dae/); scripts/fuzz.sh runs it by hand.
tooluse_add_fuzzer(fuzz_mesh_dae fuzz_mesh.cpp EXTENSION .dae LINK tooluse::mesh NO_TEST)
tooluse_add_fuzzer(fuzz_urdf fuzz_urdf.cpp LINK tooluse::kinematics)
tooluse_add_fuzzer(fuzz_settings fuzz_settings.cpp LINK tooluse::episode)
tooluse_add_fuzzer(fuzz_result_json fuzz_result_json.cpp LINK tooluse::episode)
tooluse_add_fuzzer(fuzz_trajectory_csv fuzz_trajectory_csv.cpp LINK tooluse::episode)
tooluse_add_fuzzer(fuzz_corpus_names fuzz_corpus_names.cpp LINK tooluse::core)
