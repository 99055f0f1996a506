# experiments: sweeps (a YAML file -> run directories), the local runner and the Slurm job
# array, and `brhpo report`'s statistics. Depends on the run-directory FORMAT only (config.txt,
# eval.csv, train.csv, checkpoints/, .lock): never on Bullet, the networks or the renderer.
find_package(yaml-cpp REQUIRED)

add_library(brhpo_experiments STATIC
  local_runner.cc
  report.cc
  run_state.cc
  slurm.cc
  stats.cc
  sweep.cc
  sweep_status.cc
)
target_include_directories(brhpo_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(brhpo_experiments SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(brhpo_experiments PUBLIC brhpo_common PRIVATE yaml-cpp)
brhpo_target_defaults(brhpo_experiments)
