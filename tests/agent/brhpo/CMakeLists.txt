# Tests of agent/brhpo/ (see tests/CMakeLists.txt for brhpo_add_test). They train on the
# analytic PointEnv of point_env.h, so they never need Bullet.
brhpo_add_test(agent_brhpo_reachability_test SOURCES reachability_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_config_test SOURCES config_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_agent_test SOURCES brhpo_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_trainer_test SOURCES trainer_test.cc LIBS brhpo_brhpo)

# Smoke: the `brhpo train` / `brhpo eval` commands on the real PointMaze world.
brhpo_add_test(agent_brhpo_train_cli_test SOURCES train_cli_test.cc LABEL smoke TIMEOUT 120)
add_dependencies(agent_brhpo_train_cli_test brhpo)
target_compile_definitions(agent_brhpo_train_cli_test PRIVATE BRHPO_BINARY="$<TARGET_FILE:brhpo>")
# Smoke: kill -9 at random moments and during checkpoint writes, a damaged latest.ckpt, a full
# disk (RLIMIT_FSIZE); each run, resumed, ends equal to the uninterrupted one.
brhpo_add_test(agent_brhpo_crash_resume_test SOURCES crash_resume_test.cc LIBS brhpo_brhpo
               LABEL smoke TIMEOUT 300)
add_dependencies(agent_brhpo_crash_resume_test brhpo)
target_compile_definitions(agent_brhpo_crash_resume_test PRIVATE BRHPO_BINARY="$<TARGET_FILE:brhpo>")
brhpo_add_test(agent_brhpo_run_directory_test SOURCES run_directory_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_goal_approach_test SOURCES goal_approach_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_scales_test SOURCES scales_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_evaluate_test SOURCES evaluate_test.cc LIBS brhpo_brhpo)
# EvaluateCheckpoint, EvalJson and TrainRun on the analytic PointEnv (a few hundred steps).
brhpo_add_test(agent_brhpo_checkpoint_eval_test SOURCES checkpoint_eval_test.cc
               LIBS brhpo_brhpo nlohmann_json::nlohmann_json)
# The low-level probe (`brhpo probe`) on analytic environments.
brhpo_add_test(agent_brhpo_low_probe_test SOURCES low_probe_test.cc LIBS brhpo_brhpo)
brhpo_add_test(agent_brhpo_high_qmap_test SOURCES high_qmap_test.cc LIBS brhpo_brhpo)
