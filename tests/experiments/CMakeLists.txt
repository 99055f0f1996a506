# Tests of experiments/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(experiments_test SOURCES stats_test.cc sweep_test.cc report_test.cc
  LIBS brhpo_experiments)

# `brhpo sweep` and `brhpo report` end to end on the real executable: a two-run sweep of tiny
# PointMaze runs in two processes, interrupted by SIGTERM and continued, then reported.
add_test(NAME experiments.sweep_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh $<TARGET_FILE:brhpo> ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.sweep_cli PROPERTIES LABELS smoke TIMEOUT 300)

# The sweep as a Slurm job array on a real single-node cluster started by the test (munged,
# slurmctld, slurmd on localhost); skipped, with the reason, where Slurm is not installed or
# the test is not root (scripts/install-deps.sh --cluster installs it).
add_test(NAME experiments.slurm_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:brhpo> ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.slurm_cluster PROPERTIES LABELS cluster TIMEOUT 600
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
