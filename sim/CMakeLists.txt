# The environment contract and the scene snapshot: plain headers, no Bullet.
add_library(brhpo_env_api INTERFACE)
target_include_directories(brhpo_env_api INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_env_api INTERFACE brhpo_common Eigen3::Eigen)

# sim/physics: the only Bullet code (RobotModel -> btMultiBody, stepping, state).
add_subdirectory(physics)
# sim/tasks: the tasks as GoalEnv on top of physics, worlds and robots.
add_subdirectory(tasks)
