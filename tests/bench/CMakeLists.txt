# bench/README.md's suite results block is `brhpo report bench/results/learning` output,
# checked with the lint tests (`bench/learning.sh readme` regenerates it).
add_test(NAME lint.bench_readme_report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_report_check.sh $<TARGET_FILE:brhpo> ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.bench_readme_report PROPERTIES LABELS lint TIMEOUT 120)

# `bench/learning.sh status` on made-up run directories.
add_test(NAME bench.learning_status
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/learning_status_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(bench.learning_status PROPERTIES LABELS smoke TIMEOUT 60)

# `bench/learning.sh run` with settings in the algorithm's name, with a stand-in brhpo.
add_test(NAME bench.learning_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/learning_run_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(bench.learning_run PROPERTIES LABELS smoke TIMEOUT 60)
