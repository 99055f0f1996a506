# Placeholder target until the agent and trainer land (issue 6).
add_library(brhpo_agent INTERFACE)
target_link_libraries(brhpo_agent INTERFACE brhpo_sac brhpo_env_api)
