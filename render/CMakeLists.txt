# render: OSMesa scene renderer, overlays, video and plot writers. Issue 7.
# Placeholder target until the renderer lands.
add_library(brhpo_render INTERFACE)
target_link_libraries(brhpo_render INTERFACE brhpo_env_api)
