# GoogleTest through CTest. One folder per module, mirroring the source tree.
# Labels: unit (fast, every run), smoke (short end-to-end runs, seconds), lint (format, deps).
find_package(GTest REQUIRED)
include(GoogleTest)

# brhpo_add_test(NAME SOURCES a.cc b.cc LIBS lib... [LABEL unit|smoke] [TIMEOUT s])
# Tests run from the repository root; BRHPO_SOURCE_DIR names it in code.
function(brhpo_add_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # for tests/support/
  target_compile_definitions(${name} PRIVATE BRHPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  brhpo_target_defaults(${name})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    DISCOVERY_MODE PRE_TEST)
endfunction()

# A test binary that counts every heap allocation (tests/support/counting_allocator.h): the
# replaced operator new and, through the linker's --wrap, malloc & co. The replaced operator
# delete frees with std::free what operator new took from malloc: correct, but GCC's
# -Wmismatched-new-delete cannot see through the replacement.
function(brhpo_count_allocations target)
  target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cc)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc
    -Wl,--wrap=posix_memalign -Wl,--wrap=aligned_alloc)
  target_compile_options(${target} PRIVATE -Wno-mismatched-new-delete)
endfunction()

add_subdirectory(common)
add_subdirectory(deps)
add_subdirectory(robots)
add_subdirectory(worlds)
add_subdirectory(sim)
add_subdirectory(agent)
add_subdirectory(experiments)
add_subdirectory(render)  # without rendering it reports its tests as skipped
add_subdirectory(app)
add_subdirectory(bench)
