cmake_minimum_required(VERSION 3.25)
project(brhpo VERSION 0.1.0 LANGUAGES CXX C)

# ---- Options (prefix BRHPO_) -------------------------------------------------------------
option(BRHPO_NATIVE "Tune for this CPU (-march=native); OFF for portable binaries" ON)
option(BRHPO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BRHPO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BRHPO_BUILD_BENCH "Build the benchmarks into 'brhpo bench'" ON)
option(BRHPO_WERROR "Treat warnings in our own targets as errors" ON)
option(BRHPO_WITH_RENDER "Build the OSMesa/OpenCV renderer" ON)
option(BRHPO_FUZZ "Build the fuzz targets as libFuzzer binaries (clang; fuzz/README.md)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(BRHPO_NATIVE)
  add_compile_options(-march=native)
endif()
if(BRHPO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BRHPO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BRHPO_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14); this compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library
endif()

# ---- Dependencies (the single list of packages is scripts/install-deps.sh) ----------------
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only (third-party headers are included as SYSTEM).
function(brhpo_target_defaults target)
  # GCC 12 false positives: -Wrestrict on std::string concatenation (GCC bug 105651);
  # -Warray-bounds, -Wstringop-overflow and -Wmaybe-uninitialized inside Eigen's AVX-512 code for
  # small fixed-size vectors. The sanitizer build (BRHPO_SANITIZE) covers what these would catch.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-array-bounds
      -Wno-stringop-overflow -Wno-maybe-uninitialized)
    # GCC 12's avx512fintrin.h makes its "undefined" vector as `__m512 __Y = __Y;` (GCC bug
    # 105593, fixed in 13): on a CPU with AVX-512 every masked intrinsic that Eigen or our GEMM
    # inlines reports -Wuninitialized. The clang build of .ci/run stage 2 keeps the warning.
    if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PRIVATE -Wno-uninitialized)
    endif()
  endif()
  if(BRHPO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ---- Modules (dependency direction: see design.md) -----------------------------------------
# Target names: a folder's library is brhpo_ + the folder's last component (common/ ->
# brhpo_common, sim/physics/ -> brhpo_physics, agent/sac/ -> brhpo_sac, agent/brhpo/ ->
# brhpo_brhpo, sim/ itself -> brhpo_sim); any further library of a folder adds _<what> to that
# name (brhpo_bench_sac_libtorch; brhpo_physics_test_models, which serves tests/sim/physics/).
add_subdirectory(common)
add_subdirectory(robots)
add_subdirectory(worlds)
add_subdirectory(sim)
add_subdirectory(agent)
add_subdirectory(experiments)
if(BRHPO_WITH_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(bench)
add_subdirectory(app)

if(BRHPO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
