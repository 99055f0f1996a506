# Placeholder target until the tasks land (issue 4).
add_library(brhpo_tasks INTERFACE)
target_link_libraries(brhpo_tasks INTERFACE brhpo_physics brhpo_worlds brhpo_env_api)
