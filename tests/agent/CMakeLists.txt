add_subdirectory(sac)
add_subdirectory(brhpo)
