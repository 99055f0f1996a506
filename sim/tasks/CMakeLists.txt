# sim/tasks: every task of docs/tasks.md as a GoalEnv on top of physics, worlds and robots.
add_library(brhpo_tasks STATIC
  arm_env.cc
  make_env.cc
  maze_env.cc
  task_env_base.cc
  task_world.cc
)
target_include_directories(brhpo_tasks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_tasks PUBLIC brhpo_physics brhpo_worlds brhpo_robots brhpo_sim)
brhpo_target_defaults(brhpo_tasks)
