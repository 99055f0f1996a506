# Fuzz targets (fuzz/README.md). In every build each one is also an ordinary program
# (regression_main.cc) that CTest runs over its regression inputs, tests/fuzz/<target>/
# (label unit). With BRHPO_FUZZ=ON (clang, usually with BRHPO_SANITIZE=ON) they are libFuzzer
# binaries instead, and label fuzz runs each for a fixed number of executions with a fixed seed
# from a fresh corpus of the shipped files (scripts/fuzz.sh --ci TARGET: close to the same work
# on any machine); scripts/fuzz.sh TARGET SECONDS explores for longer from a corpus that grows.
set(fuzz_libs_world_loader brhpo_worlds)
set(fuzz_libs_urdf_loader brhpo_robots)
set(fuzz_libs_config brhpo_brhpo)
set(fuzz_libs_checkpoint brhpo_brhpo brhpo_tasks)
foreach(target world_loader urdf_loader config checkpoint)
  set(exe fuzz_${target})
  add_executable(${exe} ${target}_fuzz.cc)
  target_link_libraries(${exe} PRIVATE ${fuzz_libs_${target}})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR})
  brhpo_target_defaults(${exe})
  set(regressions ${PROJECT_SOURCE_DIR}/tests/fuzz/${target})
  if(BRHPO_FUZZ)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_regressions_${target} COMMAND ${exe} -runs=0 ${regressions}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    add_test(NAME fuzz_${target}
             COMMAND env BUILD_DIR=${PROJECT_BINARY_DIR} bash scripts/fuzz.sh --ci ${target}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz
                         TIMEOUT 600)
  else()
    target_sources(${exe} PRIVATE regression_main.cc)
    add_test(NAME fuzz_regressions_${target} COMMAND ${exe} ${regressions}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  # A runaway mesh import (tests/fuzz/urdf_loader/collada-runaway-memory.bin) stops at this.
  set_tests_properties(fuzz_regressions_${target} PROPERTIES LABELS unit TIMEOUT 120
                       ENVIRONMENT BRHPO_MESH_MEMORY_MB=512)
endforeach()
