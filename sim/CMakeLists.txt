# sim/ itself (brhpo_sim): the environment contract and the scene snapshot (env.h, scene.h),
# plain headers with no Bullet. Linking it links no Bullet: that is brhpo_physics (sim/physics).
add_library(brhpo_sim INTERFACE)
target_include_directories(brhpo_sim INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_sim INTERFACE brhpo_common Eigen3::Eigen)

# sim/physics: the only Bullet code (RobotModel -> btMultiBody, stepping, state).
add_subdirectory(physics)
# sim/tasks: the tasks as GoalEnv on top of physics, worlds and robots.
add_subdirectory(tasks)
