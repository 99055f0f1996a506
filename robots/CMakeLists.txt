# robots: URDF -> RobotModel (urdfdom, assimp). Knows nothing of Bullet, OpenGL or the agent.
# Placeholder target until the loader lands (issue 3).
add_library(brhpo_robots INTERFACE)
target_include_directories(brhpo_robots INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_robots INTERFACE brhpo_common Eigen3::Eigen)
