# Placeholder target until the physics core lands (issue 3).
add_library(brhpo_physics INTERFACE)
target_link_libraries(brhpo_physics INTERFACE brhpo_env_api brhpo_robots)
