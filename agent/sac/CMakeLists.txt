# Placeholder target until the networks and SAC land (issue 5).
add_library(brhpo_sac INTERFACE)
target_link_libraries(brhpo_sac INTERFACE brhpo_common Eigen3::Eigen)
