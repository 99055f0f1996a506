# worlds: world files (*.yaml) -> WorldSpec (yaml-cpp). Knows nothing of Bullet.
# Placeholder target until the parser lands (issue 4).
add_library(brhpo_worlds INTERFACE)
target_include_directories(brhpo_worlds INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_worlds INTERFACE brhpo_common Eigen3::Eigen)
