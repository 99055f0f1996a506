# agent/brhpo: the BrHPO agent (both levels, reachability, the mutual response), evaluation, the
# resumable trainer, the run directory, a checkpoint's evaluation and a whole training run.
# Sees environments only through sim/env.h, never Bullet.
add_library(brhpo_brhpo STATIC
  brhpo.cc
  brhpo_config.cc
  checkpoint_eval.cc
  evaluate.cc
  goal_approach.cc
  high_qmap.cc
  low_probe.cc
  reachability.cc
  reachability_term.cc
  run_directory.cc
  subtask_stats.cc
  train_run.cc
  trainer.cc
)
target_include_directories(brhpo_brhpo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_brhpo PUBLIC brhpo_sac brhpo_sim brhpo_common
  PRIVATE nlohmann_json::nlohmann_json)
brhpo_target_defaults(brhpo_brhpo)
