# Tests of sim/tasks/ (see tests/CMakeLists.txt for brhpo_add_test).
add_library(brhpo_tasks_test_util STATIC task_test_util.cc)
target_link_libraries(brhpo_tasks_test_util PUBLIC brhpo_tasks brhpo_worlds)
brhpo_target_defaults(brhpo_tasks_test_util)

brhpo_add_test(tasks_env_test SOURCES task_env_test.cc physics_failure_test.cc
  LIBS brhpo_tasks_test_util LABEL unit)
brhpo_add_test(tasks_all_test SOURCES all_tasks_test.cc
  LIBS brhpo_tasks_test_util LABEL smoke TIMEOUT 300)
brhpo_add_test(tasks_scripted_test SOURCES scripted_test.cc blocks_test.cc
  LIBS brhpo_tasks_test_util LABEL smoke TIMEOUT 300)
brhpo_add_test(tasks_alloc_test SOURCES alloc_test.cc LIBS brhpo_tasks LABEL unit)
brhpo_count_allocations(tasks_alloc_test)
# Bullet's public URDFs in worlds (KUKA reaching, minitaur maze); skipped without the data.
brhpo_add_test(tasks_third_party_robots_test SOURCES third_party_robots_test.cc
  LIBS brhpo_tasks_test_util LABEL unit)
# The shipped robots' bodies, joint and actuator orders and the worlds' sizes are unchanged.
brhpo_add_test(tasks_shipped_layout_test SOURCES shipped_layout_test.cc
  LIBS brhpo_tasks brhpo_worlds LABEL unit)
