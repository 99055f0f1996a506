# Benchmarks, compiled into `brhpo bench NAME`. They print rates and ratios; they are not tests.
set(BRHPO_BENCH_SOURCES bench.cc)
if(BRHPO_BUILD_BENCH)
  list(APPEND BRHPO_BENCH_SOURCES
    bench_envs.cc
    bench_physics.cc
    bench_sac.cc
    bench_train.cc
    random_actions.cc
  )
  if(BRHPO_WITH_RENDER)
    list(APPEND BRHPO_BENCH_SOURCES bench_render.cc)
  endif()
endif()
add_library(brhpo_bench STATIC ${BRHPO_BENCH_SOURCES})
target_include_directories(brhpo_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_bench PUBLIC brhpo_common
  PRIVATE brhpo_robots brhpo_worlds brhpo_physics brhpo_tasks brhpo_sac brhpo_brhpo
          nlohmann_json::nlohmann_json Threads::Threads)
if(BRHPO_BUILD_BENCH)
  target_compile_definitions(brhpo_bench PRIVATE BRHPO_HAVE_BENCHMARKS)
endif()
if(BRHPO_WITH_RENDER)
  target_link_libraries(brhpo_bench PRIVATE brhpo_render)
  target_compile_definitions(brhpo_bench PRIVATE BRHPO_WITH_RENDER)
endif()
brhpo_target_defaults(brhpo_bench)

# LibTorch comparator of `brhpo bench sac`: optional, built only where CMake finds
# Torch (Debian libtorch-dev), as a loadable module that `brhpo bench sac` opens with dlopen:
# linking LibTorch into `brhpo` would make every start load its few hundred shared libraries.
option(BRHPO_BENCH_LIBTORCH "Compare `brhpo bench sac` against LibTorch when it is installed" ON)
target_link_libraries(brhpo_bench PRIVATE ${CMAKE_DL_LIBS})
if(BRHPO_BUILD_BENCH AND BRHPO_BENCH_LIBTORCH)
  find_package(Torch QUIET)
  if(Torch_FOUND)
    add_library(brhpo_bench_sac_libtorch MODULE bench_sac_libtorch.cc)
    target_include_directories(brhpo_bench_sac_libtorch PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(brhpo_bench_sac_libtorch PRIVATE ${TORCH_LIBRARIES})
    brhpo_target_defaults(brhpo_bench_sac_libtorch)
    add_dependencies(brhpo_bench brhpo_bench_sac_libtorch)
    target_compile_definitions(brhpo_bench PRIVATE
      BRHPO_LIBTORCH_MODULE="$<TARGET_FILE:brhpo_bench_sac_libtorch>")
  endif()
endif()

# MuJoCo comparator of `brhpo bench physics`: optional, used only where CMake finds
# MuJoCo (Debian libmujoco-dev); its CMake package needs libqhull-dev at generate time.
option(BRHPO_BENCH_MUJOCO "Compare `brhpo bench physics` against MuJoCo when it is installed" ON)
if(BRHPO_BUILD_BENCH AND BRHPO_BENCH_MUJOCO)
  find_path(BRHPO_QHULL_INCLUDE libqhull_r/libqhull_r.h)
  if(BRHPO_QHULL_INCLUDE)
    find_package(mujoco QUIET)
  endif()
  if(mujoco_FOUND AND TARGET mujoco::mujoco)
    target_link_libraries(brhpo_bench PRIVATE mujoco::mujoco)
    target_compile_definitions(brhpo_bench PRIVATE BRHPO_HAVE_MUJOCO
      BRHPO_MUJOCO_ANT_XML="${PROJECT_SOURCE_DIR}/../shared/testdata/mujoco/ant.xml")
  endif()
endif()
